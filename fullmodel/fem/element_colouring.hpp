#pragma once
// Colours of the belt's elements for an assembly that gives the same bits at any number of
// threads. No two elements of one colour share a control point, so the elements of a colour add
// into disjoint entries of the force vector and of the tangent, without atomics; the colours are
// added one after the other in a fixed order, so every entry receives its contributions in the
// same order whatever the threads. (An atomic add in thread order makes the round-off differ
// from run to run, and a slack belt's Newton path with it: docs/stability.md.)
// What all elements share (the period dof's force and its (P, P) stiffness, the energy, a force
// scale) is kept per element and summed in element order afterwards (ordered_sum).
#include <vector>

namespace beltlab::fem {

class ElementColouring {
 public:
  /// element_cps[e]: the control points of element e. Greedy in element order (so the same
  /// colours on every run): each element takes the lowest colour that no element sharing a
  /// control point with it has taken.
  explicit ElementColouring(const std::vector<std::vector<int>>& element_cps);

  int colours() const { return static_cast<int>(groups_.size()); }
  /// The elements of colour c, ascending.
  const std::vector<int>& elements(int colour) const { return groups_[colour]; }

  /// Calls fn(e) for every element: the colours in order, the elements of a colour in
  /// parallel. fn may write the entries of its element's control points without atomics.
  /// One thread team serves all colours (a barrier between colours, no fork per colour); below
  /// kMinParallelElements elements the loop runs on one thread (a colour of a few elements
  /// costs less than waking the team: the 40-element span of the single-particle test ran
  /// several times slower in parallel on a busy machine).
  template <class ElementFn>
  void for_each_element(ElementFn&& fn) const {
#pragma omp parallel if (elements_ >= kMinParallelElements)
    for (const auto& group : groups_) {
      const int n = static_cast<int>(group.size());
      // Chunks of one: a colour holds tens of elements, whose costs differ (contact).
#pragma omp for schedule(dynamic, 1)
      for (int i = 0; i < n; ++i) fn(group[i]);
    }
  }
  static constexpr int kMinParallelElements = 256;

 private:
  std::vector<std::vector<int>> groups_;
  int elements_ = 0;
};

/// The sum of the values in index order (a reduction whose order does not depend on threads).
double ordered_sum(const std::vector<double>& values);

}  // namespace beltlab::fem
