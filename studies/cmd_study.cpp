// tentacles study: the default study that scripts/study runs on the shipped datasets.
#include <memory>

#include "commands.hpp"
#include "default_study.hpp"

namespace tentacles::cli {

Subcommand add_study(CLI::App& app) {
  auto o = std::make_shared<studies::DefaultStudy>();
  CLI::App* cmd = app.add_subcommand("study", "Run the default study, writing under --out");
  cmd->add_option("--out", o->out, "results folder")->capture_default_str();
  cmd->add_option("--data-root", o->data_root,
                  "datasets folder (else $TENTACLES_DATA_ROOT, else ../shared/datasets)");
  cmd->add_flag("--full", o->full,
                "every closed-loop suite whole: the tracks x 4 obstacle seeds, all 200 roads");
  add_fan_param_options(*cmd, o->fan);
  return {cmd, [o] {
            studies::run_default_study(*o);
            return 0;
          }};
}

}  // namespace tentacles::cli
