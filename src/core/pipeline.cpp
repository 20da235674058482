/** @brief Pipeline: builds plugins by name, chains them, feeds source messages in order. */
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/plugin_loader.h>
#include <ins_ndt_fdie/attitude.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace ins_ndt_fdie {

void SolutionRecorder::OnEvent(const mrpt::system::mrptEvent& e) {
  if (auto* s = e.getAs<NavSolutionEvent>()) solutions_[s->solution.solution].push_back(s->solution);
}

Trajectory SolutionRecorder::trajectory(const std::string& solution, const Datum& datum) const {
  Trajectory out;
  auto it = solutions_.find(solution);
  if (it == solutions_.end() || !datum.isSet()) return out;
  for (const NavSolution& s : it->second) {
    if (!out.empty() && s.state.t <= out.back().time_s) continue;  // keep time strictly increasing
    TrajectoryRecord r;
    r.time_s = s.state.t;
    r.position = datum.toGeodetic(s.state.position_enu_m);
    if (s.has_velocity) {
      r.vel_east_mps = s.state.velocity_enu_mps.x();
      r.vel_north_mps = s.state.velocity_enu_mps.y();
      r.vel_up_mps = s.state.velocity_enu_mps.z();
    }
    if (s.has_attitude) {
      const EulerNedDeg euler = eulerNedFromEnuFlu(s.state.attitude);
      r.roll_deg = euler.roll_deg, r.pitch_deg = euler.pitch_deg, r.heading_deg = euler.heading_deg;
    }
    out.push_back(r);
  }
  return out;
}

Pipeline::Pipeline(const PipelineConfig& config, const std::string& output_dir,
                   const std::vector<StaticTransform>& static_transforms)
    : config_(config) {
  context_.static_transforms = static_transforms;
  context_.config_dir = std::filesystem::path(config.path).parent_path().string();
  context_.output_dir = output_dir;
  context_.primary_solution = config.primary_solution;
  if (config.datum_source == "file") context_.datum = Datum::fromFile(config.datum_file);
  for (const PluginSpec& spec : config.plugins) {
    PluginBase::Ptr plugin = createPlugin(spec.class_name, spec.module);
    plugin->setName(spec.name);
    try {
      plugin->initialize(spec.params, context_);
    } catch (const std::exception& e) {
      throw std::runtime_error(config.path + ": plugin '" + spec.name + "' (" + spec.class_name +
                               "): " + e.what());
    }
    // Every plugin sees the sensors and every plugin before it; the recorder sees all plugins.
    plugin->observeBegin(source_publisher_);
    for (auto& upstream : plugins_) plugin->observeBegin(*upstream);
    recorder_.observeBegin(*plugin);
    plugins_.push_back(plugin);
  }
}

Pipeline::~Pipeline() = default;

void Pipeline::publish(const SensorMessage& msg) {
  ++delivered_[msg.stream];
  std::visit(
      [this](const auto& payload) {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, ImuSample>) {
          source_publisher_.publishEvent(ImuEvent(payload));
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          source_publisher_.publishEvent(GnssFixEvent(payload));
        } else if constexpr (std::is_same_v<T, GnssVelocity>) {
          source_publisher_.publishEvent(GnssVelocityEvent(payload));
        } else if constexpr (std::is_same_v<T, WheelSpeed>) {
          source_publisher_.publishEvent(WheelSpeedEvent(payload));
        } else {
          source_publisher_.publishEvent(LidarScanEvent(payload));
        }
      },
      msg.payload);
}

void Pipeline::run(SensorSource& source, const ProgressCallback& progress) {
  const auto [t_begin, t_end] = source.timeSpan();
  const bool span_known = std::isfinite(t_begin) && std::isfinite(t_end) && t_end > t_begin;
  Time last_stamp = std::isfinite(t_begin) ? t_begin : 0.0;
  while (auto msg = source.next()) {
    last_stamp = stampOf(msg->payload);
    try {
      publish(*msg);
    } catch (const std::exception& e) {
      throw std::runtime_error("while processing '" + msg->stream + "' at t=" +
                               std::to_string(last_stamp) + ": " + e.what());
    }
    if (progress && span_known) progress((last_stamp - t_begin) / (t_end - t_begin));
  }
  source_publisher_.publishEvent(EndOfDataEvent(last_stamp));
  if (progress) progress(1.0);
}

}  // namespace ins_ndt_fdie
