#pragma once
/// From a model's body count, known at run time, to the compile-time N of DataTpl<Scalar, N> and
/// the algorithms: with_body_count(model.size(), f) calls f.template operator()<N>() with
/// N = model.size(). Every N from 2 to kMaxBodies is compiled into the caller.
///
///   saltus::with_body_count(model.size(), [&]<int N>() {
///     saltus::DataTpl<double, N> data;
///     ...
///   });

#include <string>
#include <utility>

#include "saltus/core/model.hpp"

namespace saltus {

namespace detail {
template <int N, typename F>
decltype(auto) with_body_count_from(int n, F&& f) {
  if constexpr (N < kMaxBodies) {
    if (n != N) return with_body_count_from<N + 1>(n, std::forward<F>(f));
  }
  return std::forward<F>(f).template operator()<N>();
}
}  // namespace detail

/// f.template operator()<n>(), for n in [2, kMaxBodies]; throws ModelError for any other n. All
/// instantiations must return the same type.
template <typename F>
decltype(auto) with_body_count(int n, F&& f) {
  if (n < 2 || n > kMaxBodies)
    throw ModelError("a model has 2 to " + std::to_string(kMaxBodies) + " bodies (got " +
                     std::to_string(n) + ")");
  return detail::with_body_count_from<2>(n, std::forward<F>(f));
}

}  // namespace saltus
