#include "rearrange/planners/method_factory.hpp"

#include <functional>
#include <utility>

#include "rearrange/core/error.hpp"
#include "rearrange/planners/arrangement_prm.hpp"
#include "rearrange/planners/birrt.hpp"
#include "rearrange/planners/direct.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/primitives/pick_place.hpp"

namespace rearrange {
namespace {

// A task planner together with the primitive it calls, so that one object owns both.
class ComposedPlanner final : public TaskPlanner {
 public:
  ComposedPlanner(std::unique_ptr<Primitive> primitive,
                  const std::function<std::unique_ptr<TaskPlanner>(Primitive&)>& makePlanner)
      : primitive_(std::move(primitive)), planner_(makePlanner(*primitive_)) {}

  std::string name() const override { return planner_->name(); }
  PlannerStatus solve(const Instance& instance, const Termination& termination) override {
    return planner_->solve(instance, termination);
  }
  void clear() override { planner_->clear(); }
  const Plan& plan() const override { return planner_->plan(); }
  PlannerData data() const override { return planner_->data(); }

 private:
  std::unique_ptr<Primitive> primitive_;
  std::unique_ptr<TaskPlanner> planner_;
};

std::unique_ptr<Primitive> makePrimitive(const std::string& name, ManipulationSpace& space,
                                         const MethodOptions& options) {
  if (name == "pp") return std::make_unique<PickPlace>(space);
  if (name == "mrs") return std::make_unique<MRS>(space);
  FmrsOptions fmrs;
  fmrs.mcr = options.mcr;
  return std::make_unique<FMRS>(space, fmrs);
}

// The (planner, primitive) of a method name: "birrt-fmrs" is ("birrt", "fmrs"), "mrs" is
// ("direct", "mrs").
std::pair<std::string, std::string> partsOf(const std::string& name) {
  const auto dash = name.find('-');
  if (dash == std::string::npos) return {"direct", name};
  return {name.substr(0, dash), name.substr(dash + 1)};
}

void requireMethod(const std::string& name) {
  if (!isMethod(name))
    throw Error(ErrorKind::UnknownName, "method",
                "'" + name + "' is not a method; choose one of: " + joinedNames(methodNames()));
}

}  // namespace

const std::vector<std::string>& methodNames() {
  static const std::vector<std::string> names = {"mrs",      "fmrs",      "prm-mrs",   "prm-fmrs",
                                                 "birrt-pp", "birrt-mrs", "birrt-fmrs"};
  return names;
}

bool isMethod(const std::string& name) {
  for (const auto& n : methodNames())
    if (n == name) return true;
  return false;
}

bool usesMcr(const std::string& name) {
  requireMethod(name);
  return partsOf(name).second == "fmrs";
}

mcr::Strategy parseMcrStrategy(const std::string& name) {
  for (mcr::Strategy strategy : {mcr::Strategy::Greedy, mcr::Strategy::Exact})
    if (name == mcr::strategyName(strategy)) return strategy;
  throw Error(ErrorKind::InvalidArgument, "--mcr",
              "'" + name + "' is not an MCR strategy; choose greedy or exact");
}

std::unique_ptr<TaskPlanner> makeMethod(const std::string& name, ManipulationSpace& space,
                                        std::uint64_t seed, const MethodOptions& options) {
  requireMethod(name);
  const std::pair<std::string, std::string> parts = partsOf(name);
  const std::string& planner = parts.first;
  std::unique_ptr<Primitive> primitive = makePrimitive(parts.second, space, options);
  return std::make_unique<ComposedPlanner>(
      std::move(primitive), [&](Primitive& p) -> std::unique_ptr<TaskPlanner> {
        if (planner == "prm") return std::make_unique<ArrangementPRM>(space, p, seed);
        if (planner == "birrt") return std::make_unique<BiRRT>(space, p, seed);
        return std::make_unique<Direct>(space, p);
      });
}

std::vector<std::string> parseMethodList(const std::string& list) {
  if (list == "all") return methodNames();
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    if (!isMethod(item))
      throw Error(
          ErrorKind::UnknownName, "--methods",
          "'" + item + "' is not a method; choose from: all, " + joinedNames(methodNames()));
    out.push_back(item);
  }
  if (out.empty()) throw Error(ErrorKind::InvalidArgument, "--methods", "no methods given");
  return out;
}

}  // namespace rearrange
