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
  auto* s = e.getAs<NavSolutionEvent>();
  if (!s) return;
  ++counts_[s->solution.solution];
  if (sink_)
    sink_(s->solution);
  else
    solutions_[s->solution.solution].push_back(s->solution);
}

TrajectoryRecord trajectoryRecordOf(const NavSolution& s, const Datum& datum) {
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
  return r;
}

Trajectory trajectoryOf(const std::vector<NavSolution>& epochs, const Datum& datum) {
  Trajectory out;
  if (!datum.isSet()) return out;
  for (const NavSolution& s : epochs) {
    if (!out.empty() && s.state.t <= out.back().time_s) continue;  // keep time strictly increasing
    out.push_back(trajectoryRecordOf(s, datum));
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
                   const std::vector<StaticTransform>& static_transforms,
                   const std::vector<std::string>& hosted)
    : config_(config) {
  context_.static_transforms = static_transforms;
  context_.config_dir = std::filesystem::path(config.path).parent_path().string();
  context_.output_dir = output_dir;
  context_.primary_solution = config.primary_solution;
  if (config.datum_source == "file") context_.datum = Datum::fromFile(config.datum_file);
  std::map<std::string, size_t> node_by_name{{kSensorsNode, 0}};
  std::string names;
  for (size_t i = 0; i < config.plugins.size(); ++i) {
    node_by_name[config.plugins[i].name] = i + 1;
    names += (i ? ", " : "") + config.plugins[i].name;
  }
  for (const std::string& name : hosted)
    if (name == kSensorsNode || node_by_name.count(name) == 0)
      throw ConfigError(config.path + ": no plugin is named '" + name + "' (its plugins: " + names +
                        ")");
  const auto is_hosted = [&hosted](const std::string& name) {
    return hosted.empty() || std::find(hosted.begin(), hosted.end(), name) != hosted.end();
  };
  observers_of_.resize(config.plugins.size() + 1);
  remote_observed_.assign(config.plugins.size() + 1, false);
  plugin_of_file_index_.resize(config.plugins.size());
  for (size_t index = 0; index < config.plugins.size(); ++index) {
    const PluginSpec& spec = config.plugins[index];
    PluginBase::Ptr plugin;
    if (is_hosted(spec.name)) {
      plugin = createPlugin(spec.class_name, spec.module);
      plugin->setName(spec.name);
      try {
        plugin->initialize(spec.params, context_);
      } catch (const std::exception& e) {
        throw std::runtime_error(config.path + ": plugin '" + spec.name + "' (" + spec.class_name +
                                 "): " + e.what());
      }
    }
    for (const std::string& observed : spec.observes) {
      const auto node = node_by_name.find(observed);
      if (node == node_by_name.end() || node->second == index + 1)
        throw ConfigError(config.path + ": plugin '" + spec.name + "': observes '" + observed +
                          "', which is not " + kSensorsNode + " or another plugin's name");
      if (plugin) {
        observers_of_[node->second].push_back(index);
      } else {
        remote_observed_[node->second] = true;
      }
    }
    if (!plugin) continue;
    taps_.push_back(std::make_unique<OutputTap>(*this, index + 1));
    taps_.back()->observeBegin(*plugin);
    recorder_.observeBegin(*plugin);
    plugins_.push_back(plugin);
    plugin_of_file_index_[index] = plugin;
  }
  // Within one node's observers, the file's plugin order (what a delivery loop visits).
  for (auto& observers : observers_of_) std::sort(observers.begin(), observers.end());
}

Pipeline::~Pipeline() = default;

bool Pipeline::hasRemoteObserver(const std::string& plugin) const {
  for (size_t i = 0; i < config_.plugins.size(); ++i)
    if (config_.plugins[i].name == plugin) return remote_observed_[i + 1];
  return false;
}

void Pipeline::enqueue(size_t sender, const mrpt::system::mrptEvent& e) {
  const auto* timed = dynamic_cast<const TimedEvent*>(&e);
  const std::string& name = sender > 0 ? config_.plugins[sender - 1].name : kSensorsNode;
  if (timed == nullptr)
    throw std::logic_error("plugin '" + name + "' published an event that is not a TimedEvent");
  if (sender > 0) ++published_[name];
  CascadePath path;  // an input: the root of its cascade
  if (delivering_) {
    path = delivering_path_;
    path.push_back(published_in_handler_++);
  } else if (sender > 0) {  // published outside any handler: after the current root
    path = {static_cast<uint32_t>(sender - 1), published_in_handler_++};
  }
  if (sender > 0 && remote_observed_[sender] && remote_bound_) remote_bound_(name, path, *timed);
  if (observers_of_[sender].empty()) return;
  if (!queue_.try_emplace(std::move(path), Queued{sender, timed->clone()}).second)
    throw std::logic_error("two events of '" + name + "' at one place of a cascade");
}

void Pipeline::deliverTo(size_t file_index, const CascadePath& path, const TimedEvent& e) {
  struct Delivering {  // the context of the handler's publications, also when it throws
    Pipeline& p;
    ~Delivering() { p.delivering_ = false; }
  } context{*this};
  delivering_ = true;
  delivering_path_ = path;
  delivering_path_.push_back(static_cast<uint32_t>(file_index));
  published_in_handler_ = 0;
  plugin_of_file_index_[file_index]->deliver(e);
}

void Pipeline::drain() {
  std::vector<size_t> delivered_by_sender(observers_of_.size(), 0);
  size_t delivered = 0;
  while (!queue_.empty()) {
    auto entry = queue_.extract(queue_.begin());
    const Queued& queued = entry.mapped();
    if (queued.only_observer >= 0) {
      deliverTo(static_cast<size_t>(queued.only_observer), entry.key(), *queued.event);
    } else {
      for (size_t observer : observers_of_[queued.sender])
        deliverTo(observer, entry.key(), *queued.event);
    }
    ++delivered_by_sender[queued.sender];
    if (++delivered <= kMaxEventsPerInput) continue;
    queue_.clear();
    std::string senders;  // the plugins that produced most of the cascade
    for (size_t node = 1; node < delivered_by_sender.size(); ++node)
      if (delivered_by_sender[node] * 100 > delivered)
        senders += " '" + config_.plugins[node - 1].name + "'";
    throw std::runtime_error(config_.path + ": one input caused more than " +
                             std::to_string(kMaxEventsPerInput) + " events: the plugins" + senders +
                             " keep answering each other (a cycle in 'observes' that does not "
                             "settle)");
  }
}

void Pipeline::feed(const SensorMessage& msg) {
  enqueueInput(msg);
  drain();
}

void Pipeline::enqueueInput(const SensorMessage& msg) {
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
}

void Pipeline::enqueueEndOfData(const std::string& plugin, Time last_stamp) {
  for (size_t i = 0; i < plugin_of_file_index_.size(); ++i) {
    if (!plugin_of_file_index_[i] || plugin_of_file_index_[i]->name() != plugin) continue;
    queue_.try_emplace(CascadePath{},
                       Queued{i + 1, std::make_shared<EndOfDataEvent>(last_stamp), int(i)});
    return;
  }
  throw std::logic_error("end of data for '" + plugin + "', which this pipeline does not host");
}

void Pipeline::enqueueRemote(const std::string& sender, CascadePath path,
                             std::shared_ptr<const TimedEvent> event) {
  for (size_t i = 0; i < plugin_of_file_index_.size(); ++i) {
    if (config_.plugins[i].name != sender) continue;
    if (plugin_of_file_index_[i])
      throw std::logic_error("'" + sender + "' is hosted here: its events are not remote");
    if (observers_of_[i + 1].empty()) return;
    if (!queue_.try_emplace(std::move(path), Queued{i + 1, std::move(event)}).second)
      throw std::logic_error("two events of '" + sender + "' at one place of a cascade");
    return;
  }
  throw std::logic_error("an event of '" + sender + "', which is not a plugin of " + config_.path);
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
      throw std::runtime_error("while processing '" + msg->stream +
                               "' at t=" + std::to_string(last_stamp) + ": " + e.what());
    }
    if (progress && span_known) progress((last_stamp - t_begin) / (t_end - t_begin));
  }
  endOfData(last_stamp);
  if (progress) progress(1.0);
}

void Pipeline::endOfData(Time last_stamp) {
  // Every plugin learns that the data ended, whatever it observes, in the file's order; what
  // one publishes then (e.g. the RTS solution) reaches its observers before the next is told.
  for (auto& plugin : plugins_) {
    enqueueEndOfData(plugin->name(), last_stamp);
    drain();
  }
}

}  // namespace ins_ndt_fdie
