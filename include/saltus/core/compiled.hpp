#pragma once
/// forward_dynamics() for double, compiled into the saltus library (saltus::saltus, not the
/// header-only saltus::core) for chains of N = 2, 3, 4, 6 and 8 bodies.
///
/// The templates are compiled for whatever target the including code is built for; on plain
/// x86-64 that is SSE2 without fused multiply-adds. These are the library's own copies: with
/// runtime dispatch (SALTUS_RUNTIME_DISPATCH, on by default in GCC builds for x86-64 Linux) each
/// is compiled both for x86-64-v3 (AVX2, FMA) and for the build's target, and the program runs the
/// one its CPU supports, as the jump simulator's right-hand side does. The results equal
/// forward_dynamics()'s to rounding (the fused multiply-adds of the x86-64-v3 code).

#include "saltus/core/data.hpp"
#include "saltus/core/dynamics.hpp"
#include "saltus/core/model.hpp"

namespace saltus {

/// The chain sizes compiled into the library.
template <int N>
inline constexpr bool kCompiledChain = N == 2 || N == 3 || N == 4 || N == 6 || N == 8;

/// forward_dynamics(model, data, U, W, Ni, contact) on the library's compiled code: dW/dt (and
/// data.Gamma1 when pinned) for the state (U, W) under link torques N_i. Returns data.Wdot.
template <int N>
requires kCompiledChain<N>
const typename DataTpl<double, N>::VectorW& forward_dynamics_compiled(
    const ModelTpl<double>& model, DataTpl<double, N>& data, const VectorU<double, N>& U,
    const VectorU<double, N>& W, const LinkTorques<double, N>& Ni, Contact contact);

}  // namespace saltus
