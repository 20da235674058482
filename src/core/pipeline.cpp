/** @brief Pipeline: builds plugins by name, chains them, feeds source messages in order. */
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/plugin_loader.h>
#include <ins_ndt_fdie/attitude.h>

#include <ins_ndt_fdie/config.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace ins_ndt_fdie {

void SolutionRecorder::OnEvent(const mrpt::system::mrptEvent& e) {
  if (auto* s = e.getAs<NavSolutionEvent>()) solutions_[s->solution.solution].push_back(s->solution);
}

Trajectory trajectoryOf(const std::vector<NavSolution>& epochs, const Datum& datum) {
  Trajectory out;
  if (!datum.isSet()) return out;
  for (const NavSolution& s : epochs) {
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

Trajectory SolutionRecorder::trajectory(const std::string& solution, const Datum& datum) const {
  auto it = solutions_.find(solution);
  if (it == solutions_.end()) return {};
  return trajectoryOf(it->second, datum);
}

/** Observes one plugin and queues everything it publishes. */
class Pipeline::OutputTap : public mrpt::system::CObserver {
 public:
  OutputTap(Pipeline& pipeline, size_t node) : pipeline_(pipeline), node_(node) {}

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override { pipeline_.enqueue(node_, e); }

 private:
  Pipeline& pipeline_;
  size_t node_;
};

Pipeline::Pipeline(const PipelineConfig& config, const std::string& output_dir,
                   const std::vector<StaticTransform>& static_transforms)
    : config_(config) {
  context_.static_transforms = static_transforms;
  context_.config_dir = std::filesystem::path(config.path).parent_path().string();
  context_.output_dir = output_dir;
  if (config.datum_source == "file") context_.datum = Datum::fromFile(config.datum_file);
  std::map<std::string, size_t> node_by_name{{kSensorsNode, 0}};
  for (size_t i = 0; i < config.plugins.size(); ++i) node_by_name[config.plugins[i].name] = i + 1;
  observers_of_.resize(config.plugins.size() + 1);
  for (const PluginSpec& spec : config.plugins) {
    PluginBase::Ptr plugin = createPlugin(spec.class_name, spec.module);
    plugin->setName(spec.name);
    try {
      plugin->initialize(spec.params, context_);
    } catch (const std::exception& e) {
      throw std::runtime_error(config.path + ": plugin '" + spec.name + "' (" + spec.class_name +
                               "): " + e.what());
    }
    const size_t index = plugins_.size();
    for (const std::string& observed : spec.observes) {
      const auto node = node_by_name.find(observed);
      if (node == node_by_name.end() || node->second == index + 1)
        throw ConfigError(config.path + ": plugin '" + spec.name + "': observes '" + observed +
                          "', which is not " + kSensorsNode + " or another plugin's name");
      observers_of_[node->second].push_back(index);
    }
    taps_.push_back(std::make_unique<OutputTap>(*this, index + 1));
    taps_.back()->observeBegin(*plugin);
    recorder_.observeBegin(*plugin);
    plugins_.push_back(plugin);
  }
  // Within one node's observers, the file's plugin order (what a delivery loop visits).
  for (auto& observers : observers_of_) std::sort(observers.begin(), observers.end());
}

Pipeline::~Pipeline() = default;

void Pipeline::enqueue(size_t sender, const mrpt::system::mrptEvent& e) {
  const auto* timed = dynamic_cast<const TimedEvent*>(&e);
  if (timed == nullptr)
    throw std::logic_error("plugin '" + plugins_[sender - 1]->name() +
                           "' published an event that is not a TimedEvent");
  if (sender > 0) ++published_[plugins_[sender - 1]->name()];
  if (!observers_of_[sender].empty()) queue_.emplace_back(sender, timed->clone());
}

void Pipeline::drain() {
  std::vector<size_t> delivered_by_sender(observers_of_.size(), 0);
  size_t delivered = 0;
  while (!queue_.empty()) {
    const auto [sender, event] = std::move(queue_.front());
    queue_.pop_front();
    for (size_t observer : observers_of_[sender]) plugins_[observer]->deliver(*event);
    ++delivered_by_sender[sender];
    if (++delivered <= kMaxEventsPerInput) continue;
    queue_.clear();
    std::string senders;  // the plugins that produced most of the cascade
    for (size_t node = 1; node < delivered_by_sender.size(); ++node)
      if (delivered_by_sender[node] * 100 > delivered)
        senders += " '" + plugins_[node - 1]->name() + "'";
    throw std::runtime_error(config_.path + ": one input caused more than " +
                             std::to_string(kMaxEventsPerInput) + " events: the plugins" +
                             senders +
                             " keep answering each other (a cycle in 'observes' that does not "
                             "settle)");
  }
}

void Pipeline::feed(const SensorMessage& msg) {
  ++delivered_[msg.stream];
  std::visit(
      [this](const auto& payload) {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, ImuSample>) {
          enqueue(0, ImuEvent(payload));
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          enqueue(0, GnssFixEvent(payload));
        } else if constexpr (std::is_same_v<T, GnssVelocity>) {
          enqueue(0, GnssVelocityEvent(payload));
        } else if constexpr (std::is_same_v<T, WheelSpeed>) {
          enqueue(0, WheelSpeedEvent(payload));
        } else {
          enqueue(0, LidarScanEvent(payload));
        }
      },
      msg.payload);
  drain();
}

void Pipeline::run(SensorSource& source, const ProgressCallback& progress) {
  const auto [t_begin, t_end] = source.timeSpan();
  const bool span_known = std::isfinite(t_begin) && std::isfinite(t_end) && t_end > t_begin;
  Time last_stamp = std::isfinite(t_begin) ? t_begin : 0.0;
  while (auto msg = source.next()) {
    last_stamp = stampOf(msg->payload);
    try {
      feed(*msg);
    } catch (const std::exception& e) {
      throw std::runtime_error("while processing '" + msg->stream + "' at t=" +
                               std::to_string(last_stamp) + ": " + e.what());
    }
    if (progress && span_known) progress((last_stamp - t_begin) / (t_end - t_begin));
  }
  endOfData(last_stamp);
  if (progress) progress(1.0);
}

void Pipeline::endOfData(Time last_stamp) {
  // Every plugin learns that the data ended, whatever it observes, in the file's order; what
  // one publishes then (e.g. the RTS solution) reaches its observers before the next is told.
  const EndOfDataEvent end(last_stamp);
  for (auto& plugin : plugins_) {
    plugin->deliver(end);
    drain();
  }
}

}  // namespace ins_ndt_fdie
