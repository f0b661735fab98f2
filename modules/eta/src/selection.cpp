#include "lida/eta/selection.hpp"

#include <sstream>

#include <lida/config.hpp>

namespace lida::eta {

const std::vector<std::string>& Selection::module_keys() {
  static const std::vector<std::string> keys{"eta", "theta", "error_threshold", "sign_step", "forgetting"};
  return keys;
}

void Selection::configure(const Params& p, ModuleContext& ctx, bool has_feedback, Diagnostics& diag) {
  name_ = p.get_string("eta_policy");
  policy_ = {};
  ExtensionRequest request;
  request.name = name_;
  request.where = p.mark("eta_policy");
  request.params = p.get_yaml("eta_params");
  request.params_where = p.mark("eta_params");
  for (const auto& key : module_keys()) {
    const auto it = p.values().find(key);
    if (it != p.values().end()) request.inherited[key] = InheritedValue{it->second, p.mark(key), p.was_given(key)};
  }
  const std::size_t errors = diag.size();
  Extension<Policy> policy = ctx.registry().make_extension<Policy>(request, diag);
  if (!policy) return;
  policy->connect(PolicyContext{name_, ctx.connection<LongTermMemory>("long_term_memory"), has_feedback, p, diag});
  if (diag.size() == errors) policy_ = std::move(policy);
}

double Selection::state_value(const std::string& key, double fallback) const {
  for (const auto& [k, v] : policy_->state())
    if (k == key) return v;
  return fallback;
}

std::string Selection::describe() const {
  std::ostringstream os;
  os << name_;
  for (const auto& [k, v] : policy_->state()) os << " " << k << "=" << v;
  return os.str();
}

}  // namespace lida::eta
