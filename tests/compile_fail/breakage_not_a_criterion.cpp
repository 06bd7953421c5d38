// expect: ParallelBond: the breakage criterion needs `BreakCheck<S> check(
// A parallel bond whose breakage criterion is not one.
#include <icedem/bond/parallel_bond.hpp>
struct NotACriterion {
  int check = 0;
};
int main() {
  icedem::ParallelBond<double, NotACriterion> b;
  return b.creation().gap_tolerance > 0 ? 0 : 1;
}
