// Uses a few public types of the installed library; exits 0 when they behave.
#include <rearrange/core/arrangement.hpp>
#include <rearrange/core/termination.hpp>
#include <rearrange/space/manipulation_space.hpp>

int main() {
  const rearrange::Arrangement a{0, 1}, b{0, 2};
  const rearrange::Termination t = rearrange::Termination::afterWork(1);
  t.count();
  return (a.differingObjects(b).size() == 1 && t.shouldStop()) ? 0 : 1;
}
