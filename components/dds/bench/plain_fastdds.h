// Plain Fast DDS, the way an application writes it without Saviour: fastddsgen's generated
// PubSubType, DataWriter/DataReader with a listener that takes samples on Fast DDS's own
// thread. The baseline the Saviour layer is measured against; same QoS as the layer's
// benchmark profile.
#ifndef SAVIOUR_DDS_BENCH_PLAIN_FASTDDS_H_
#define SAVIOUR_DDS_BENCH_PLAIN_FASTDDS_H_

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <string>

namespace saviour::bench {

namespace fdds = eprosima::fastdds::dds;

// Reliable and volatile everywhere; keep-all (256, blocking when full) except for the echo's
// replies, which keep the last 16: a reply written from the listener must never block, since
// the blocked thread would be the one that processes the acknowledgements.
template <class QosT>
void BenchQos(QosT* qos, bool keep_last = false) {
  qos->reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos->durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos->history().kind = keep_last ? fdds::KEEP_LAST_HISTORY_QOS : fdds::KEEP_ALL_HISTORY_QOS;
  qos->history().depth = 16;
  qos->resource_limits().max_samples = 256;
  qos->resource_limits().max_instances = 1;
  qos->resource_limits().max_samples_per_instance = 256;
  qos->endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// One participant with a writer on `out_topic` and a reader on `in_topic` of type Msg, whose
// samples go to `on_sample` on Fast DDS's listener thread.
template <class Msg, class PubSubType>
class PlainEndpoint : public fdds::DataReaderListener {
 public:
  PlainEndpoint(int domain, const std::string& out_topic, const std::string& in_topic,
                std::function<void(Msg&)> on_sample, bool replies = false)
      : on_sample_(std::move(on_sample)) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
    fdds::TypeSupport type(new PubSubType());
    type.register_type(participant_);
    auto* out =
        participant_->create_topic(out_topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* in = participant_->create_topic(in_topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
    BenchQos(&wqos, replies);
    wqos.representation().m_value = {fdds::XCDR_DATA_REPRESENTATION};
    writer_ = publisher_->create_datawriter(out, wqos);
    fdds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
    BenchQos(&rqos);
    rqos.type_consistency().representation.m_value = {fdds::XCDR_DATA_REPRESENTATION};
    reader_ = subscriber_->create_datareader(in, rqos, this);
  }
  ~PlainEndpoint() override {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  // Retries while the writer's history is full (reliable keep-all); gives up after ~10 s.
  bool Write(Msg& msg) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      if (writer_->write(&msg)) return true;
    }
    return false;
  }

  int Matched() {
    fdds::PublicationMatchedStatus w;
    writer_->get_publication_matched_status(w);
    fdds::SubscriptionMatchedStatus r;
    reader_->get_subscription_matched_status(r);
    return std::min(w.current_count, r.current_count);
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_);
    }
  }

 private:
  std::function<void(Msg&)> on_sample_;
  Msg sample_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace saviour::bench

#endif  // SAVIOUR_DDS_BENCH_PLAIN_FASTDDS_H_
