#pragma once
/// @file Component registration. A component is a class constructed from a Node&; it
/// registers itself with one macro in one .cpp:
///
///   HYFCQ_REGISTER_COMPONENT(my_ns::GroundTracker, "ground_tracker")
///
/// The CMake function hyfcq_add_component() builds it as a plugin library
/// (lib/libhyfcq_component_<name>.so) and a standalone executable (bin/hyfcq-<name>).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/runtime/node.hpp"

namespace hyfcq::runtime {

/// Base of every component (owned by the container).
class Component {
 public:
  virtual ~Component() = default;
};

using ComponentFactory = std::function<std::unique_ptr<Component>(Node&)>;

/// Process-wide registry of component factories, filled by static registrars.
class ComponentRegistry {
 public:
  static ComponentRegistry& instance();
  void add(const std::string& name, ComponentFactory factory);
  /// nullptr if unknown.
  const ComponentFactory* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, ComponentFactory> factories_;
};

/// Registers a factory at static-initialization time.
struct ComponentRegistrar {
  ComponentRegistrar(const char* name, ComponentFactory factory) {
    ComponentRegistry::instance().add(name, std::move(factory));
  }
};

#define HYFCQ_CONCAT_INNER(a, b) a##b
#define HYFCQ_CONCAT(a, b) HYFCQ_CONCAT_INNER(a, b)
/// Registers `Class` (constructible from hyfcq::runtime::Node&) under `name`.
#define HYFCQ_REGISTER_COMPONENT(Class, name)                                          \
  static const ::hyfcq::runtime::ComponentRegistrar HYFCQ_CONCAT(hyfcq_registrar_,      \
                                                                 __LINE__){             \
      name, [](::hyfcq::runtime::Node& node) -> std::unique_ptr<::hyfcq::runtime::Component> { \
        return std::make_unique<Class>(node);                                           \
      }};

/// Loads lib/libhyfcq_component_<name>.so (searching HYFCQ_PLUGIN_PATH, then the lib/ dir
/// beside the running executable) unless `name` is already registered.
/// @throws std::runtime_error naming the plugin and the paths tried.
void load_component_plugin(const std::string& name);

}  // namespace hyfcq::runtime
