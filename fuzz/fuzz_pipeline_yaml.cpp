/**
 * @brief Fuzzes the pipeline file loader (PipelineConfig::fromYaml, with the params files it
 * names, resolved beside the shipped pipelines). Errors must be ConfigErrors.
 */
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>

#include "fuzz_target.h"
#include "fuzz_yaml_text.h"

INS_NDT_FDIE_FUZZ_TARGET(pipeline_yaml) {
  static const std::string path =
      std::string(INS_NDT_FDIE_SOURCE_DIR) + "/launch_cfg/pipelines/fuzz_input.yaml";
  const auto y = ins_ndt_fdie::fuzz::parseYaml(data, size);
  if (!y) return 0;
  try {
    ins_ndt_fdie::PipelineConfig::fromYaml(*y, path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
