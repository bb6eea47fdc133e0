#include "engine/batch/item_plan.h"

#include "engine/batch/file_digest.h"
#include "engine/core/error.h"
#include "engine/scan/run_config.h"

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string exportTarget(const std::string& format) {
  const std::string folder = std::string(item_files::kExports) + "/" + format;
  if (format == "pcd" || format == "ply") {
    return folder + "/labels." + format;
  }
  if (format == "semantickitti") {
    return folder + "/labels";
  }
  if (format == "json") {
    return folder + "/apples.json";
  }
  return folder;  // the 2D formats write a folder
}

}  // namespace

ItemPlan planItem(const BatchItem& item, const json& baseConfig) {
  ItemPlan plan;
  json merged = baseConfig.is_object() ? baseConfig : json::object();
  merged.merge_patch(item.configOverrides);
  plan.config = scan::runConfigToJson(scan::runConfigFromJson(merged, "item " + item.id + " config"));
  plan.configSha256 = sha256Hex(plan.config.dump());

  const std::string seed = std::to_string(item.seed);
  const std::vector<std::string> sampler = {"--seed",         seed,     "--config", item_files::kConfig, "--out",
                                            item_files::kRun, "--quiet"};
  const auto withSampler = [&](std::vector<std::string> args) {
    args.insert(args.end(), sampler.begin(), sampler.end());
    return args;
  };
  std::string sessionForExport;
  switch (item.kind) {
    case InputKind::Session:
      plan.commands.push_back({"scan", withSampler({"scan", "--session", item.inputs.front().string()}), {}, {}});
      sessionForExport = item.inputs.front().string();
      break;
    case InputKind::Simulated:
      plan.commands.push_back({"scan",
                               withSampler({"scan", "--preset", item.preset, "--views", std::to_string(item.views),
                                            "--save-session", item_files::kSession}),
                               {},
                               {}});
      sessionForExport = item_files::kSession;
      break;
    case InputKind::Bag:
      plan.commands.push_back(
          {"scan", {"import-bag", "--bag", item.inputs.front().string(), "--out", item_files::kSession}, {}, {}});
      plan.commands.push_back({"scan", withSampler({"scan", "--session", item_files::kSession}), {}, {}});
      sessionForExport = item_files::kSession;
      break;
    case InputKind::RgbdFrame: {
      std::vector<std::string> import = {"import-rgbd",           "--color",      item.inputs[0].string(), "--depth",
                                         item.inputs[1].string(), "--intrinsics", item.inputs[2].string(), "--out",
                                         item_files::kCloud};
      if (!item.rgbdPose.empty()) {
        import.insert(import.end(), {"--pose", item.rgbdPose});
      }
      plan.commands.push_back({"scan", import, {}, {}});
      plan.commands.push_back({"scan", withSampler({"segment", "--cloud", item_files::kCloud}), {}, {}});
      break;
    }
    case InputKind::Cloud:
      plan.commands.push_back({"scan", withSampler({"segment", "--cloud", item.inputs.front().string()}), {}, {}});
      break;
  }

  const std::string run = item_files::kRun;
  for (const BatchStep& step : item.steps) {
    if (step.kind == BatchStep::Kind::Evaluate) {
      const std::string gt =
          item.groundTruth ? item.groundTruth->string() : std::string(item_files::kSession) + "/scene_gt.json";
      // Detection, part association and (with a simulated session's truth) point labels, in one JSON object.
      const std::vector<std::string> args = {"evaluate", "--pred", run + "/apples.json", "--gt", gt, "--json"};
      plan.commands.push_back({step.name(), args, item_files::kEvaluation, {}});
    } else if (step.kind == BatchStep::Kind::Export) {
      std::vector<std::string> args = {
          "export", "--run", run, "--format", step.format, "--out", exportTarget(step.format)};
      if (!sessionForExport.empty() &&
          (step.format == "coco" || step.format == "voc" || step.format == "yolo" || step.format == "masks")) {
        args.insert(args.end(), {"--session", sessionForExport});
      }
      const std::string target = exportTarget(step.format);
      const bool writesFolder = target == std::string(item_files::kExports) + "/" + step.format;
      plan.commands.push_back(
          {step.name(), args, {}, writesFolder ? item_files::kExports : fs::path(target).parent_path().string()});
    }
  }

  json settings = {{"config", plan.config}, {"kind", kindName(item.kind)}, {"commands", json::array()}};
  for (const StepCommand& command : plan.commands) {
    settings["commands"].push_back(command.args);
  }
  plan.settingsSha256 = sha256Hex(settings.dump());
  return plan;
}

}  // namespace pomeseg::batch
