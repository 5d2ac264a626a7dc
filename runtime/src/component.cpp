#include "hyfcq/runtime/component.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace hyfcq::runtime {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

void ComponentRegistry::add(const std::string& name, ComponentFactory factory) {
  factories_[name] = std::move(factory);
}

const ComponentFactory* ComponentRegistry::find(const std::string& name) const {
  auto it = factories_.find(name);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : factories_) out.push_back(kv.first);
  return out;
}

namespace {
std::vector<std::filesystem::path> plugin_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("HYFCQ_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
      if (!dir.empty()) dirs.emplace_back(dir);
    }
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "lib");
    dirs.push_back(exe.parent_path());
  }
  return dirs;
}
}  // namespace

void load_component_plugin(const std::string& name) {
  if (ComponentRegistry::instance().find(name)) return;
  const std::string file = "libhyfcq_component_" + name + ".so";
  std::string tried;
  for (const auto& dir : plugin_dirs()) {
    const auto path = dir / file;
    tried += "\n  " + path.string();
    if (!std::filesystem::exists(path)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle == nullptr) {
      throw std::runtime_error("cannot load plugin '" + name + "' from " + path.string() + ": " +
                               dlerror());
    }
    if (!ComponentRegistry::instance().find(name)) {
      throw std::runtime_error("plugin " + path.string() + " does not register component '" +
                               name + "'");
    }
    return;
  }
  std::string known;
  for (const auto& n : ComponentRegistry::instance().names()) known += " " + n;
  throw std::runtime_error("unknown component plugin '" + name + "': " + file +
                           " not found; tried:" + tried +
                           (known.empty() ? "" : "\n  already loaded:" + known));
}

}  // namespace hyfcq::runtime
