#pragma once
/// The tree's topology, in one place for every algorithm: parents, the two traversal orders and
/// subtree sums. Bodies are listed parent first (validate(Model) checks it), so body order
/// 0, 1, ..., N-1 visits every parent before its children (root to leaves), and N-1, ..., 0
/// every child before its parent (leaves to root), as in Pinocchio's `parents` and MuJoCo's
/// `body_parentid`.

#include <array>
#include <string>
#include <vector>

#include "saltus/core/model.hpp"

namespace saltus {

/// Whether body a is body b or one of its ancestors (a lies on the path from the root to b).
template <typename Scalar>
bool is_ancestor(const ModelTpl<Scalar>& model, int a, int b) {
  for (int c = b; c >= 0; c = model.bodies[c].parent)
    if (c == a) return true;
  return false;
}

/// The children of body i, in body order.
template <typename Scalar>
std::vector<int> children(const ModelTpl<Scalar>& model, int i) {
  std::vector<int> out;
  for (int c = i + 1; c < model.size(); ++c)
    if (model.bodies[c].parent == i) out.push_back(c);
  return out;
}

/// The children of body j, in body order, into kids; returns how many there are. For the loops of
/// the algorithms, without allocation.
template <int N, typename Scalar>
int children_of(const ModelTpl<Scalar>& model, int j, std::array<int, N>& kids) {
  int count = 0;
  for (int c = j + 1; c < N; ++c)
    if (model.bodies[c].parent == j) kids[count++] = c;
  return count;
}

/// Adds every body's value into its parent's, leaves to root: value[i] becomes the sum over the
/// subtree rooted at i (the body and all its descendants).
template <typename Scalar, typename Values>
void accumulate_subtrees(const ModelTpl<Scalar>& model, Values& value) {
  for (int i = model.size() - 1; i > 0; --i) value[model.bodies[i].parent] += value[i];
}

/// mu_i: the mass of the subtree rooted at body i.
template <int N, typename Scalar>
std::array<Scalar, N> subtree_masses(const ModelTpl<Scalar>& model) {
  std::array<Scalar, N> mu;
  for (int i = 0; i < N; ++i) mu[i] = model.bodies[i].mass;
  accumulate_subtrees(model, mu);
  return mu;
}

/// For the path from the root to body j: toward[a] is the child of a on that path for every
/// strict ancestor a of j, and -1 for every other body.
template <int N, typename Scalar>
std::array<int, N> path_children(const ModelTpl<Scalar>& model, int j) {
  std::array<int, N> toward;
  toward.fill(-1);
  for (int c = j; c > 0; c = model.bodies[c].parent) toward[model.bodies[c].parent] = c;
  return toward;
}

}  // namespace saltus
