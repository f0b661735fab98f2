// The youBot world's parameters read into a WorldConfig: the flat and the structured forms,
// the URDF path resolved, the data directories (world_adapter.hpp).

#include "lida/youbot/world_adapter.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <system_error>

#include <lida/bundled_files.hpp>
#include <lida/fields.hpp>
#include <lida/format.hpp>
#include <lida/messages.hpp>

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/urdf_lookup.hpp"

namespace lida::youbot {
namespace {

namespace fs = std::filesystem;

bool given(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

// Where each WorldConfig field came from: a flat parameter, or a node inside a structured one.
struct Location {
  std::string param;  // non-empty: a flat parameter (or a structured one that was not given)
  YAML::Node node;
};

class ConfigReader {
 public:
  ConfigReader(const Params& p, Diagnostics& diag) : p_(p), diag_(diag) {}

  WorldConfig read() {
    WorldConfig c;
    for (const std::string& name : p_.order()) set_location(name, Location{name, {}});

    c.physics.dt = p_.get_double("dt");
    c.physics.substeps_per_tick = static_cast<int>(p_.get_int("substeps_per_tick"));
    c.physics.solver_iterations = static_cast<int>(p_.get_int("solver_iterations"));
    c.physics.solver_residual_threshold = p_.get_double("solver_residual_threshold");
    c.physics.joint_friction =
        p_.get_string("joint_friction") == "explicit" ? JointFriction::Explicit : JointFriction::Constraint;
    vec3_param("gravity", c.physics.gravity);
    pose_param("arm_base", c.arm_base);
    c.tip_link = p_.get_string("tip_link");
    vec3_param("tip_offset", c.tip_offset);
    c.initial_joint_positions = p_.get_doubles("initial_joint_positions");
    c.link_friction = p_.get_double("link_friction");
    c.seed = static_cast<std::uint64_t>(p_.get_int("seed"));

    if (YAML::Node n; group("servo", n)) {
      Fields f(p_, n, "servo", diag_);
      c.servo.kp = f.numbers("kp", c.servo.kp, 0.0, 1e6);
      c.servo.kd = f.numbers("kd", c.servo.kd, 0.0, 1e6);
      c.servo.gravity_compensation = f.boolean("gravity_compensation", c.servo.gravity_compensation);
      f.finish();
    }
    if (YAML::Node n; group("gripper", n)) {
      Fields f(p_, n, "gripper", diag_);
      c.gripper.finger_joints = f.strings("finger_joints", c.gripper.finger_joints);
      c.gripper.force = f.number("force", c.gripper.force, 0.0, 1e4);
      c.gripper.speed = f.number("speed", c.gripper.speed, 0.0, 100.0);
      c.gripper.friction = f.number("friction", c.gripper.friction, 0.0, 10.0);
      c.gripper.fixed_constraint_grasp = f.boolean("fixed_constraint_grasp", c.gripper.fixed_constraint_grasp);
      f.finish();
    }
    if (YAML::Node n; group("table", n)) {
      Fields f(p_, n, "table", diag_);
      vec3(f, "size", c.table.size, 0.0, 100.0);
      pose(f, "pose", c.table.pose);
      c.table.friction = f.number("friction", c.table.friction, 0.0, 10.0);
      f.finish();
    }
    if (YAML::Node n; group("object", n)) {
      Fields f(p_, n, "object", diag_);
      vec3(f, "size", c.object.size, 0.0, 10.0);
      c.object.mass = f.number("mass", c.object.mass, 0.0, 100.0);
      c.object.friction = f.number("friction", c.object.friction, 0.0, 10.0);
      pose(f, "pose", c.object.pose);
      f.finish();
    }
    if (YAML::Node n; group("noise", n)) {
      Fields f(p_, n, "noise", diag_);
      c.noise.joint_position = f.number("joint_position", c.noise.joint_position, 0.0, 1.0);
      c.noise.joint_velocity = f.number("joint_velocity", c.noise.joint_velocity, 0.0, 10.0);
      c.noise.gripper_opening = f.number("gripper_opening", c.noise.gripper_opening, 0.0, 0.1);
      c.noise.finger_force = f.number("finger_force", c.noise.finger_force, 0.0, 100.0);
      f.finish();
    }
    if (YAML::Node n; group("faults", n)) {
      Fields f(p_, n, "faults", diag_);
      c.faults.max_joint_speed_ratio = f.number("max_joint_speed_ratio", c.faults.max_joint_speed_ratio, 1.0, 1000.0);
      c.faults.max_finger_speed = f.number("max_finger_speed", c.faults.max_finger_speed, 0.0, 1000.0);
      c.faults.object_below_table_margin =
          f.number("object_below_table_margin", c.faults.object_below_table_margin, 0.0, 10.0);
      f.finish();
    }
    return c;
  }

  // Turns one message of lida::youbot::validate ("field: what") into a diagnostic at the
  // parameter, or the position inside a structured parameter, that the field came from.
  void report(const std::string& message) {
    const auto colon = message.find(": ");
    if (colon == std::string::npos) {
      diag_.add(p_.error("", message));
      return;
    }
    std::string key = message.substr(0, colon);
    const std::string what = message.substr(colon + 2);
    if (key == "urdf_path") key = "urdf";
    if (key.rfind("physics.", 0) == 0) key = key.substr(8);
    std::string suffix;
    for (;;) {
      if (auto it = locations_.find(key); it != locations_.end()) {
        Diagnostic d;
        if (!it->second.param.empty()) {
          d = p_.error(it->second.param, what);
          d.path += suffix;
        } else {
          d = p_.error_at(it->second.node, key + suffix, what);
        }
        diag_.add(std::move(d));
        return;
      }
      const auto dot = key.rfind('.');
      const auto bracket = key.rfind('[');
      std::size_t cut = std::string::npos;
      if (dot != std::string::npos) cut = dot;
      if (bracket != std::string::npos && (cut == std::string::npos || bracket > cut)) cut = bracket;
      if (cut == std::string::npos || cut == 0) {
        diag_.add(p_.error("", message));
        return;
      }
      suffix = key.substr(cut) + suffix;
      key = key.substr(0, cut);
    }
  }

 private:
  // Reads a structured parameter into `out`; false when it was not given. Records its nodes.
  bool group(const std::string& name, YAML::Node& out) {
    out = p_.get_yaml(name);
    if (!given(out)) return false;
    record(out, name);
    return true;
  }

  // Erase, then emplace: assigning a YAML::Node would write through to the document.
  void set_location(const std::string& path, Location loc) {
    locations_.erase(path);
    locations_.emplace(path, std::move(loc));
  }

  void record(const YAML::Node& n, const std::string& path) {
    set_location(path, Location{{}, n});
    if (n.IsMap()) {
      for (auto it = n.begin(); it != n.end(); ++it)
        if (it->first.IsScalar()) record(it->second, path + "." + it->first.Scalar());
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) record(n[i], path + "[" + std::to_string(i) + "]");
    }
  }

  void vec3_param(const std::string& name, Vec3& out) {
    const std::vector<double>& v = p_.get_doubles(name);
    if (v.size() != 3) {
      diag_.add(p_.error(name, "expected 3 numbers (x, y, z), got " + std::to_string(v.size())));
      return;
    }
    std::copy(v.begin(), v.end(), out.begin());
  }

  void pose_param(const std::string& name, PoseConfig& out) {
    if (YAML::Node n; group(name, n)) read_pose(n, name, out);
  }

  void pose(Fields& parent, const std::string& key, PoseConfig& out) {
    if (const YAML::Node n = parent.node(key); n.IsDefined()) read_pose(n, parent.child(key), out);
  }

  void read_pose(const YAML::Node& n, const std::string& path, PoseConfig& out) {
    Fields f(p_, n, path, diag_);
    vec3(f, "xyz", out.xyz, -100.0, 100.0);
    vec3(f, "rpy", out.rpy, -10.0, 10.0);
    f.finish();
  }

  static void vec3(Fields& f, const std::string& key, Vec3& out, double min, double max) {
    const std::vector<double> v = f.numbers(key, std::vector<double>(out.begin(), out.end()), min, max, out.size());
    std::copy(v.begin(), v.end(), out.begin());
  }

  const Params& p_;
  Diagnostics& diag_;
  std::map<std::string, Location> locations_;
};

std::string directory_of(const std::string& file) {
  if (file.empty()) return {};
  const fs::path dir = fs::path(file).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

}  // namespace

std::vector<std::string> youbot_data_dirs() {
  std::vector<std::string> out;
  for (const char* source : {kSourceUrdfFolder, kSourceScriptsFolder}) {
    const std::string dir = bundled_path(kInstalledDataFolder, source);
    std::error_code ec;
    if (dir.empty() || !fs::is_directory(dir, ec)) continue;
    if (std::find(out.begin(), out.end(), dir) == out.end()) out.push_back(dir);
  }
  return out;
}

std::string find_youbot_data_file(const std::string& name) {
  for (const std::string& dir : youbot_data_dirs()) {
    std::error_code ec;
    const fs::path p = fs::path(dir) / name;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

std::string resolve_urdf_path(const std::string& ref, const std::string& base_dir, std::vector<std::string>& tried) {
  return find_urdf(ref, base_dir, youbot_data_dirs(), tried);
}

WorldConfig world_config_from_params(const Params& params, Diagnostics& diag) {
  ConfigReader reader(params, diag);
  WorldConfig config = reader.read();

  const std::string ref = params.get_string("urdf");
  // The directory of the file that set it; for an override (a mark with no line: its "file" is
  // the --set text), the file being loaded.
  const SourceMark set_by = params.mark("urdf");
  std::string base = set_by.line > 0 ? directory_of(set_by.file) : std::string();
  if (base.empty() && params.origin().line > 0) base = directory_of(params.origin().file);
  std::vector<std::string> tried;
  config.urdf_path = resolve_urdf_path(ref, base, tried);
  if (config.urdf_path.empty()) {
    std::string list;
    for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
    std::vector<std::string> why;
    if (!list.empty()) why.push_back("tried " + list);
    if (youbot_data_dirs().empty()) {
      const std::string bundled = bundled_path(kInstalledDataFolder, kSourceUrdfFolder);
      why.push_back("the bundled youBot files' folder " + (bundled.empty() ? std::string("share/lida/youbot") : bundled) +
                    " is missing");
    }
    std::string where;
    for (const std::string& w : why) where += (where.empty() ? " (" : "; ") + w;
    if (!where.empty()) where += ")";
    diag.add(params.error("urdf", "no URDF file '" + (ref.empty() ? std::string(kBundledUrdfName) : ref) + "'" + where));
    for (const std::string& m : validate(config))
      if (m.rfind("urdf_path:", 0) != 0) reader.report(m);
    return config;
  }
  std::vector<std::string> messages;
  try {
    const ArmModel model = ArmModel::from_urdf_file(config.urdf_path);
    messages = validate(config, model);
  } catch (const std::exception& e) {
    diag.add(params.error("urdf", e.what()));
    messages = validate(config);
  }
  for (const std::string& m : messages) reader.report(m);
  return config;
}

}  // namespace lida::youbot
