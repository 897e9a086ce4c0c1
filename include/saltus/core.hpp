#pragma once
/// The rigid-body core of saltus: model, data, kinematics, dynamics, impulses, quantities.

#include "saltus/core/attitude.hpp"
#include "saltus/core/data.hpp"
#include "saltus/core/dynamics.hpp"
#include "saltus/core/impulse.hpp"
#include "saltus/core/kinematics.hpp"
#include "saltus/core/math.hpp"
#include "saltus/core/model.hpp"
#include "saltus/core/quantities.hpp"
#include "saltus/core/squat.hpp"
