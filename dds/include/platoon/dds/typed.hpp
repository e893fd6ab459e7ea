#pragma once
// Typed topics, writers and readers over the generated C descriptors.
// TopicTraits<T> (in wire.hpp) maps each IDL struct to its descriptor.
#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "platoon/dds/entity.hpp"
#include "platoon/dds/error.hpp"
#include "platoon/dds/listener.hpp"
#include "platoon/dds/participant.hpp"
#include "platoon/dds/qos.hpp"

namespace platoon::dds {

template <class T>
struct TopicTraits;  // specialised per wire type: descriptor()

template <class T>
class Topic {
 public:
  Topic(const Participant& participant, std::string_view name)
      : entity_(check(dds_create_topic(participant.get(), &TopicTraits<T>::descriptor(),
                                       std::string(name).c_str(), nullptr, nullptr),
                      "dds_create_topic " + std::string(name))),
        name_(name) {}
  dds_entity_t get() const { return entity_.get(); }
  const std::string& name() const { return name_; }

 private:
  Entity entity_;
  std::string name_;
};

template <class T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : entity_(check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr),
                      "dds_create_writer " + topic.name())) {}

  // Hot path: error value, no exception. Negative: the DDS error code.
  [[nodiscard]] dds_return_t write(const T& sample) { return dds_write(entity_.get(), &sample); }

  // Number of readers currently matched.
  uint32_t matched() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(entity_.get(), &status),
          "dds_get_publication_matched_status");
    return status.current_count;
  }
  // Readers ever matched: grows when a new reader appears, even while a dead
  // one is still counted as matched (until its participant lease expires).
  uint32_t total_matched() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(entity_.get(), &status),
          "dds_get_publication_matched_status");
    return status.total_count;
  }
  // Waits until every matched reader has acknowledged every sample written.
  // DDS_RETCODE_TIMEOUT when some did not within `timeout`.
  [[nodiscard]] dds_return_t wait_for_acks(dds_duration_t timeout) {
    return dds_wait_for_acks(entity_.get(), timeout);
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

template <class T>
class Reader {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : entity_(check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr),
                      "dds_create_reader " + topic.name())) {}
  // With a listener: its callbacks may run on Cyclone's thread before this
  // constructor returns. Cyclone copies the listener; `listener` may go.
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos,
         const Listener& listener)
      : entity_(check(dds_create_reader(participant.get(), topic.get(), qos.get(), listener.get()),
                      "dds_create_reader " + topic.name())) {}

  // Takes every available sample (loaned, no copy) and calls on_sample(const
  // T&) -- or on_sample(const T&, const dds_sample_info_t&) -- for each valid
  // one. Returns the number taken or a negative DDS code.
  template <class F>
  [[nodiscard]] dds_return_t take_each(F&& on_sample) {
    constexpr int32_t kBatch = 64;
    dds_return_t total = 0;
    for (;;) {
      std::array<void*, kBatch> samples{};
      std::array<dds_sample_info_t, kBatch> infos{};
      const dds_return_t n = dds_take(entity_.get(), samples.data(), infos.data(), kBatch, kBatch);
      if (n < 0) return n;
      for (int32_t i = 0; i < n; ++i) {
        const dds_sample_info_t& info = infos[static_cast<std::size_t>(i)];
        if (!info.valid_data) continue;
        const T& sample = *static_cast<const T*>(samples[static_cast<std::size_t>(i)]);
        if constexpr (std::is_invocable_v<F, const T&, const dds_sample_info_t&>) {
          on_sample(sample, info);
        } else {
          on_sample(sample);
        }
      }
      if (n > 0) dds_return_loan(entity_.get(), samples.data(), n);
      total += n;
      if (n < kBatch) return total;
    }
  }

  // Installs `listener` on the reader from now on (nullptr: removes it).
  // Cyclone copies it, and it returns only once no callback of the old one
  // is running, so after set_listener(nullptr) none runs any more.
  void set_listener(const Listener* listener) {
    check(dds_set_listener(entity_.get(), listener != nullptr ? listener->get() : nullptr),
          "dds_set_listener");
  }

  // Number of writers currently matched.
  uint32_t matched() const {
    dds_subscription_matched_status_t status{};
    check(dds_get_subscription_matched_status(entity_.get(), &status),
          "dds_get_subscription_matched_status");
    return status.current_count;
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

namespace detail {
// Constructed before the writer or reader that uses it (a base declared first).
template <class T>
struct OwnTopic {
  Topic<T> topic;
};
}  // namespace detail

// The writer of a topic of the table in wire.hpp (`Spec`, e.g. topics::Bsm):
// creates the topic and takes the QoS the table gives. `name_args` are the
// topic name's parameters (topics::RxFrame: the receiver).
template <class Spec>
class TopicWriter : private detail::OwnTopic<typename Spec::Type>,
                    public Writer<typename Spec::Type> {
 public:
  template <class... NameArgs>
  explicit TopicWriter(const Participant& participant, NameArgs&&... name_args)
      : detail::OwnTopic<typename Spec::Type>{Topic<typename Spec::Type>(
            participant, Spec::name(std::forward<NameArgs>(name_args)...))},
        Writer<typename Spec::Type>(participant, this->topic, Spec::writer_qos()) {}
  const std::string& topic_name() const { return this->topic.name(); }
};

// Tag of an observer's reader (Spec::observer_reader_qos()).
struct AsObserver {};
inline constexpr AsObserver as_observer{};

// The reader of a topic of the table in wire.hpp; see TopicWriter.
template <class Spec>
class TopicReader : private detail::OwnTopic<typename Spec::Type>,
                    public Reader<typename Spec::Type> {
 public:
  template <class... NameArgs>
  requires(!((std::is_same_v<std::remove_cvref_t<NameArgs>, Listener> ||
              std::is_same_v<std::remove_cvref_t<NameArgs>, AsObserver>) ||
             ...)) explicit TopicReader(const Participant& participant, NameArgs&&... name_args)
      : detail::OwnTopic<typename Spec::Type>{Topic<typename Spec::Type>(
            participant, Spec::name(std::forward<NameArgs>(name_args)...))},
        Reader<typename Spec::Type>(participant, this->topic, Spec::reader_qos()) {}
  // An observer's reader of a recorded stream (see AsObserver).
  template <class... NameArgs>
  TopicReader(const Participant& participant, AsObserver, NameArgs&&... name_args)
      : detail::OwnTopic<typename Spec::Type>{Topic<typename Spec::Type>(
            participant, Spec::name(std::forward<NameArgs>(name_args)...))},
        Reader<typename Spec::Type>(participant, this->topic, Spec::observer_reader_qos()) {}
  // With a listener (its callbacks may run before the constructor returns).
  template <class... NameArgs>
  TopicReader(const Participant& participant, const Listener& listener, NameArgs&&... name_args)
      : detail::OwnTopic<typename Spec::Type>{Topic<typename Spec::Type>(
            participant, Spec::name(std::forward<NameArgs>(name_args)...))},
        Reader<typename Spec::Type>(participant, this->topic, Spec::reader_qos(), listener) {}
  const std::string& topic_name() const { return this->topic.name(); }
};

// A waitset with one read condition per attached reader and a trigger that
// another thread (or a signal handler's flag poller) can use to wake it.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);

  template <class T>
  void attach(const Reader<T>& reader) {
    attach_reader(reader.get());
  }
  // Blocks until data is available on an attached reader, the trigger is set,
  // or the timeout passes. Returns the number of triggered conditions (0 on
  // timeout) or a negative DDS code.
  [[nodiscard]] dds_return_t wait(std::chrono::nanoseconds timeout);
  // Absolute deadline variant (CLOCK_REALTIME ns, as dds_time()).
  [[nodiscard]] dds_return_t wait_until(dds_time_t deadline);
  void trigger();

 private:
  void attach_reader(dds_entity_t reader);
  Entity waitset_;
  std::vector<Entity> conditions_;
};

}  // namespace platoon::dds
