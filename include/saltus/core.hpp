#pragma once
/// The rigid-body core of saltus: model, topology, data, kinematics, dynamics, impulses,
/// quantities. (saltus/core/reference.hpp holds the plain dense versions, for tests.)

#include "saltus/core/anthropometry.hpp"
#include "saltus/core/attitude.hpp"
#include "saltus/core/body_count.hpp"
#include "saltus/core/compliant.hpp"
#include "saltus/core/contact.hpp"
#include "saltus/core/data.hpp"
#include "saltus/core/dynamics.hpp"
#include "saltus/core/impact.hpp"
#include "saltus/core/impulse.hpp"
#include "saltus/core/kinematics.hpp"
#include "saltus/core/math.hpp"
#include "saltus/core/model.hpp"
#include "saltus/core/points.hpp"
#include "saltus/core/quantities.hpp"
#include "saltus/core/squat.hpp"
#include "saltus/core/topology.hpp"
