#include "hyfcq/runtime/node.hpp"

namespace hyfcq::runtime {

Node::Node(NodeContext context) : ctx_(std::move(context)) {
  if (!ctx_.params) ctx_.params = std::make_unique<Parameters>(ctx_.name, YAML::Node(), "defaults");
  if (!ctx_.logger) ctx_.logger = make_logger(ctx_.name);
}

void Node::request_shutdown(const std::string& reason, int exit_code) {
  ctx_.logger->info("requests shutdown (exit code {}): {}", exit_code, reason);
  if (ctx_.request_shutdown) ctx_.request_shutdown(reason, exit_code);
}

}  // namespace hyfcq::runtime
