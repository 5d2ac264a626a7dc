// hyfcq: the project's command line, the runtime's CLI framework and verbs plus hyfcq's own.
// `hyfcq --help` lists the subcommands.
#include "cli.hpp"
#include "hyfcq/topics/topics.hpp"
#include "verbs.hpp"

int main(int argc, char** argv) {
  using namespace hyfcq::cli;
  hyfcq::topics::register_topics();
  std::vector<Verb> verbs = runtime_verbs();
  // hyfcq's verbs, where `hyfcq --help` has always listed them.
  insert_verbs(verbs, "component",
               {{"bench", "Benchmarks (not tests): latency", configure_bench},
                {"experiment", "Run one of the paper's experiments (Sect. VI) as seeded lockstep simulations",
                 configure_experiment}});
  insert_verbs(verbs, "security", {{"faults", "Fault campaigns over multi-process deployments", configure_faults}});
  return run_cli("hyfcq", "hyfcq: autonomy stack for hybrid flying-crawling quadrotors (DDS, no ROS 2)", verbs,
                 argc, argv);
}
