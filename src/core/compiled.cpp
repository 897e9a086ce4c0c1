// The library's compiled copies of forward_dynamics() for double (saltus/core/compiled.hpp).
#include "saltus/core/compiled.hpp"

#include "../dispatch.hpp"

namespace saltus {
namespace {

/// The member is cloned per target (SALTUS_DISPATCH), as the vector and matrix operations of
/// src/jump/ are.
template <int N>
struct CompiledDynamics {
  SALTUS_DISPATCH static const typename DataTpl<double, N>::VectorW& run(
      const ModelTpl<double>& model, DataTpl<double, N>& data, const VectorU<double, N>& U,
      const VectorU<double, N>& W, const LinkTorques<double, N>& Ni, Contact contact) {
    return forward_dynamics(model, data, U, W, Ni, contact);
  }
};

}  // namespace

template <int N>
requires kCompiledChain<N>
const typename DataTpl<double, N>::VectorW& forward_dynamics_compiled(
    const ModelTpl<double>& model, DataTpl<double, N>& data, const VectorU<double, N>& U,
    const VectorU<double, N>& W, const LinkTorques<double, N>& Ni, Contact contact) {
  return CompiledDynamics<N>::run(model, data, U, W, Ni, contact);
}

#define SALTUS_INSTANTIATE(N)                                                  \
  template const DataTpl<double, N>::VectorW& forward_dynamics_compiled<N>(    \
      const ModelTpl<double>&, DataTpl<double, N>&, const VectorU<double, N>&, \
      const VectorU<double, N>&, const LinkTorques<double, N>&, Contact);
SALTUS_INSTANTIATE(2)
SALTUS_INSTANTIATE(3)
SALTUS_INSTANTIATE(4)
SALTUS_INSTANTIATE(6)
SALTUS_INSTANTIATE(8)
#undef SALTUS_INSTANTIATE

}  // namespace saltus
