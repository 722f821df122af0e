#include "streams.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "sleigh/wire/loan.h"
#include "sleigh/wire/translate.h"

namespace sleigh::client {
namespace {

using std::chrono::milliseconds;
using wire::Endpoint;

// A stream over one reader: a waitset with a read condition; `convert` returns nullopt to skip
// a sample (invalid data, another instance).
template <class T, class Sample>
class DdsSource final : public Stream<T>::Source {
 public:
  using Convert = std::function<std::optional<T>(const Sample&, const dds_sample_info_t&)>;
  DdsSource(dds_entity_t pp, dds_entity_t reader, Convert convert)
      : reader_(reader), convert_(std::move(convert)) {
    waitset_ = dds_create_waitset(pp);
    const dds_entity_t cond = dds_create_readcondition(reader_, DDS_ANY_STATE);
    if (waitset_ < 0 || cond < 0 || dds_waitset_attach(waitset_, cond, 0) < 0)
      throw std::runtime_error("cannot create a waitset for a stream");
  }
  ~DdsSource() override {
    dds_delete(waitset_);
    dds_delete(reader_);
  }
  std::optional<T> Next(milliseconds timeout) override {
    const auto deadline = SteadyClock::now() + timeout;
    for (;;) {
      if (!queue_.empty()) {
        T v = std::move(queue_.front());
        queue_.pop_front();
        return v;
      }
      Take();
      if (!queue_.empty()) continue;
      const auto left = deadline - SteadyClock::now();
      if (left <= SteadyClock::duration::zero()) return std::nullopt;
      dds_waitset_wait(waitset_, nullptr, 0, Nanos(left));
    }
  }

 private:
  void Take() {
    constexpr int kBatch = 256;
    void* buf[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const int n = dds_take(reader_, buf, info, kBatch, kBatch);
    const wire::Loan loan(reader_, buf, n);
    for (int i = 0; i < n; ++i)
      if (auto v = convert_(*static_cast<const Sample*>(buf[i]), info[i]))
        queue_.push_back(std::move(*v));
  }

  dds_entity_t reader_;
  dds_entity_t waitset_ = 0;
  Convert convert_;
  std::deque<T> queue_;
};

// The IDL type of a protocol type's topic.
template <class T>
using SampleOf = decltype(wire::WireBuffer<T>::sample);

// Data samples only; with `id` (types keyed by instance id), of that instance only.
template <class T>
typename DdsSource<T, SampleOf<T>>::Convert DataOf(const std::string& id) {
  return [id](const SampleOf<T>& s, const dds_sample_info_t& info) -> std::optional<T> {
    if (!info.valid_data) return std::nullopt;
    if constexpr (std::is_same_v<T, State> || std::is_same_v<T, ControllerReport>)
      if (!id.empty() && id != s.id) return std::nullopt;
    return wire::FromWire(s);
  };
}

}  // namespace

template <class T>
std::unique_ptr<Stream<T>> Streams::Subscribe(int depth, const std::string& id) {
  const dds_entity_t pp = session_.participant();
  const dds_entity_t topic =
      session_.Topic(wire::TopicOf<T>::kTopic, wire::TopicOf<T>::Descriptor());
  const dds_entity_t r = MakeReader(pp, topic, wire::TopicOf<T>::kTopic, depth);
  return std::make_unique<Stream<T>>(
      std::make_unique<DdsSource<T, SampleOf<T>>>(pp, r, DataOf<T>(id)));
}
// Subscribe<T> for every type of protocol::Streams, instantiated and emitted here where it is
// defined (an object with external linkage holds their addresses): a new stream type needs
// nothing in this file. Client::Subscribe<T> (client.cc) is emitted the same way.
template <class... T>
constexpr auto SubscribeEach(std::tuple<T...>*) {
  return std::make_tuple(&Streams::Subscribe<T>...);
}
extern const auto kStreamsSubscribeEach = SubscribeEach(static_cast<protocol::Streams*>(nullptr));

struct TorqueWriter::Impl {
  dds_entity_t writer = 0;
  std::string id;
  double lease = 0.0;
  uint64_t seq = 0;
};

TorqueWriter::TorqueWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TorqueWriter::~TorqueWriter() { dds_delete(impl_->writer); }

void TorqueWriter::Send(double tau, uint64_t answers) {
  const sleigh_TorqueCommand c =
      wire::ToWire(protocol::TorqueSample{impl_->id, tau, ++impl_->seq, answers});
  const dds_return_t rc = dds_write(impl_->writer, &c);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("torque write failed: " + wire::DdsError(rc));
  dds_write_flush(impl_->writer);  // in case the process turned write batching on
}

void TorqueWriter::AssertAlive() { dds_assert_liveliness(impl_->writer); }
const std::string& TorqueWriter::id() const { return impl_->id; }
double TorqueWriter::lease() const { return impl_->lease; }

std::unique_ptr<TorqueWriter> Streams::MakeTorqueWriter(const std::string& id, double lease_s) {
  auto impl = std::make_unique<TorqueWriter::Impl>();
  impl->id = id;
  impl->lease = lease_s;
  auto qos = wire::MakeQos(wire::Topic::kTorque, Endpoint::kWriter, lease_s);
  const dds_entity_t topic = session_.Topic(wire::Topic::kTorque, &sleigh_TorqueCommand_desc);
  impl->writer = dds_create_writer(session_.participant(), topic, qos.get(), nullptr);
  if (impl->writer < 0)
    throw std::runtime_error("cannot create the torque writer: " + wire::DdsError(impl->writer));
  const dds_entity_t handle = impl->writer;
  auto writer = std::make_unique<TorqueWriter>(std::move(impl));
  const auto& o = session_.options();
  if (!session_.WaitUntil([&] { return MatchedReaders(handle) > 0; },
                          SteadyClock::now() + o.timeout, kStatusPoll))
    throw RequestError(ErrorCode::kTimeout,
                       "no sleighd torque reader matched within " + Seconds(o.timeout));
  return writer;
}

void Streams::SendGoal(const protocol::GoalRequest& goal) {
  wire::GoalBuffer w;
  try {
    wire::ToWire(goal, &w);
  } catch (const std::invalid_argument& e) {
    throw RequestError(ErrorCode::kInvalidGoal, e.what());
  }
  std::lock_guard<std::mutex> lock(goal_mu_);
  if (goal_writer_ == 0) {
    auto qos = wire::MakeQos(wire::Topic::kGoal, Endpoint::kWriter);
    const dds_entity_t topic = session_.Topic(wire::Topic::kGoal, &sleigh_Goal_desc);
    const dds_entity_t writer =
        dds_create_writer(session_.participant(), topic, qos.get(), nullptr);
    if (writer < 0)
      throw std::runtime_error("cannot create the goal writer: " + wire::DdsError(writer));
    goal_writer_ = writer;
    // Volatile: wait (within the timeout) for the server's goal reader, or the first goal is lost.
    const auto& o = session_.options();
    if (!session_.WaitUntil([&] { return MatchedReaders(writer) > 0; },
                            SteadyClock::now() + o.timeout, kStatusPoll))
      throw RequestError(ErrorCode::kTimeout,
                         "no sleighd goal reader matched within " + Seconds(o.timeout));
  }
  const dds_return_t rc = dds_write(goal_writer_, &w.sample);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("goal write failed: " + wire::DdsError(rc));
  dds_write_flush(goal_writer_);
}

}  // namespace sleigh::client
