#pragma once
// Tests of a body count the library may not compile (CMake option SALTUS_BODY_COUNTS).
#include <gtest/gtest.h>

#include "saltus/jump/simulator.hpp"

/// Skips the test, naming the count, unless this build of the library compiles the jump for
/// `n` bodies (saltus::body_count_compiled).
#define SALTUS_SKIP_UNLESS_COMPILED(n)                                               \
  if (const int saltus_bodies_ = (n); saltus::body_count_compiled(saltus_bodies_)) { \
  } else                                                                             \
    GTEST_SKIP() << "needs " << saltus_bodies_                                       \
                 << " bodies, which this build does not compile (SALTUS_BODY_COUNTS)"
