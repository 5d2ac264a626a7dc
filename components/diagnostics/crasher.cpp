// crasher: aborts its process after a delay (tests of the launcher's restart policy).
#include <cstdlib>

#include "hyfcq/runtime/component.hpp"

namespace hyfcq::diagnostics {

namespace rt = hyfcq::runtime;

class Crasher final : public rt::Component {
 public:
  explicit Crasher(rt::Node& node)
      : after_s_(node.params().declare_double("after_s", 0.5, {0.0, 3600.0}, "s",
                                              "time until abort()")),
        exit_code_(node.params().declare_int("exit_code", -1, {-1, 255}, "",
                                             "-1: abort(); else exit with this code")) {
    node.logger().warn("will {} in {} s", exit_code_ < 0 ? "abort" : "exit", after_s_);
    timer_ = node.create_timer(static_cast<int64_t>(after_s_ * 1e9) + 1, [this] {
      if (exit_code_ < 0) std::abort();
      std::_Exit(static_cast<int>(exit_code_));
    });
  }

 private:
  double after_s_;
  int64_t exit_code_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::diagnostics

HYFCQ_REGISTER_COMPONENT(hyfcq::diagnostics::Crasher, "crasher")
