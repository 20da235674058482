/** @brief Test plugins: Echo turns IMU samples into solutions; NotAPlugin is a plain CObject. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/sensor_source.h>

namespace ins_ndt_fdie_test {

struct EchoParams {
  std::string solution_name = "echo";
  double offset_m = 0.0;
  template <class V>
  void visit(V& v) {
    v.text("solution_name", solution_name);
    v.number("offset_m", offset_m, -100.0, 100.0);
  }
};

/** Publishes one NavSolution per IMU sample, at x = offset_m + number of samples seen. */
class Echo : public ins_ndt_fdie::PluginBase {
  DEFINE_MRPT_OBJECT(Echo, ins_ndt_fdie_test)
 public:
  void initialize(const mrpt::containers::yaml& params,
                  const ins_ndt_fdie::PipelineContext& context) override;
  ins_ndt_fdie::HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;
  std::vector<double> stamps_seen;
  bool end_of_data_seen = false;

 protected:
  void onImu(const ins_ndt_fdie::ImuEvent& e) override;
  void onEndOfData(const ins_ndt_fdie::EndOfDataEvent& e) override;

 private:
  EchoParams params_;
};

class NotAPlugin : public mrpt::rtti::CObject {
  DEFINE_MRPT_OBJECT(NotAPlugin, ins_ndt_fdie_test)
};

/** A source over a fixed list of messages. */
class VectorSource : public ins_ndt_fdie::SensorSource {
 public:
  explicit VectorSource(std::vector<ins_ndt_fdie::SensorMessage> messages)
      : messages_(std::move(messages)) {}
  std::optional<ins_ndt_fdie::SensorMessage> next() override {
    if (index_ >= messages_.size()) return std::nullopt;
    return messages_[index_++];
  }
  std::pair<double, double> timeSpan() const override {
    if (messages_.empty()) return {NAN, NAN};
    return {ins_ndt_fdie::stampOf(messages_.front().payload),
            ins_ndt_fdie::stampOf(messages_.back().payload)};
  }
  const ins_ndt_fdie::InputStats& stats() const override { return stats_; }

 private:
  std::vector<ins_ndt_fdie::SensorMessage> messages_;
  size_t index_ = 0;
  ins_ndt_fdie::InputStats stats_;
};

}  // namespace ins_ndt_fdie_test
