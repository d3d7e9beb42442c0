// Typed topics, writers and readers over the idlc-generated C types.
//
// Ownership: a sample taken from a Reader lives in an Owned<T>, which frees what the
// deserialiser allocated (sequences) when it goes. Samples handed to Writer::write are
// only read. Readers and writers are used from one thread each; the underlying DDS
// calls are thread-safe.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "common/dds/entity.hpp"
#include "common/dds/error.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "msgs_reflect.hpp"

namespace cohelm::dds {

/// A T whose contents (sequences) were allocated by DDS; move-only, frees them on destruction.
template <class T>
class Owned {
 public:
  Owned() { std::memset(static_cast<void*>(&v_), 0, sizeof(T)); }
  ~Owned() { dds_sample_free(&v_, msgs::Reflect<T>::descriptor(), DDS_FREE_CONTENTS); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : Owned() { swap(o); }
  Owned& operator=(Owned&& o) noexcept {
    swap(o);
    return *this;
  }
  void swap(Owned& o) noexcept {
    alignas(T) unsigned char tmp[sizeof(T)];
    std::memcpy(tmp, &v_, sizeof(T));
    std::memcpy(static_cast<void*>(&v_), &o.v_, sizeof(T));
    std::memcpy(static_cast<void*>(&o.v_), tmp, sizeof(T));
  }
  T& get() { return v_; }
  const T& get() const { return v_; }
  T* operator->() { return &v_; }
  const T* operator->() const { return &v_; }

 private:
  T v_;
};

/// The DDS topic a ROS 2 node (rmw_cyclonedds) sees as /cohelm/<name>.
inline std::string ros2_topic_name(const std::string& name) { return "rt/cohelm/" + name; }

template <class T>
class Topic {
 public:
  /// ros2: the topic ros2_topic_name(name) with T's ROS 2 type name (same C layout).
  Topic(const Participant& pp, const std::string& name, bool ros2 = false)
      : name_(ros2 ? ros2_topic_name(name) : name),
        e_(pp.check_access(
            dds_create_topic(pp.handle(),
                             ros2 ? msgs::Reflect<T>::ros2_descriptor() : msgs::Reflect<T>::descriptor(),
                             name_.c_str(), nullptr, nullptr),
            "dds_create_topic", name_)) {}
  dds_entity_t handle() const { return e_.handle(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity e_;
};

/// Counts of the status events a writer can see (each call returns the change since the last).
struct WriterEvents {
  int32_t matched_current{0};  ///< readers matched now
  int32_t matched_change{0};   ///< change in matched readers since last poll
  uint32_t deadline_missed_change{0};
  uint32_t liveliness_lost_change{0};
};

template <class T>
class Writer {
 public:
  /// With cfg.ros2_names every sample is also written on ros2_topic_name(topic), ROS 2 type.
  Writer(const Participant& pp, const std::string& topic, Profile profile, const QosConfig& cfg)
      : topic_(pp, topic) {
    Qos q = make_qos(profile, cfg);
    e_ = Entity(pp.check_access(dds_create_writer(pp.handle(), topic_.handle(), q.get(), nullptr),
                                "dds_create_writer", topic));
    if (cfg.ros2_names) {
      ros2_topic_ = std::make_unique<Topic<T>>(pp, topic, true);
      ros2_ = Entity(pp.check_access(dds_create_writer(pp.handle(), ros2_topic_->handle(), q.get(), nullptr),
                                     "dds_create_writer", ros2_topic_->name()));
    }
    check(
        dds_set_status_mask(e_.handle(), DDS_PUBLICATION_MATCHED_STATUS | DDS_OFFERED_DEADLINE_MISSED_STATUS |
                                             DDS_LIVELINESS_LOST_STATUS),
        "dds_set_status_mask");
  }

  /// Publishes one sample; false (and the error counted, last rc kept) on failure. Never throws.
  bool write(const T& sample) {
    dds_return_t rc = dds_write(e_.handle(), &sample);
    if (rc >= 0 && ros2_topic_) rc = dds_write(ros2_.handle(), &sample);
    if (rc < 0) {
      ++errors_;
      last_rc_ = rc;
      return false;
    }
    return true;
  }

  WriterEvents poll_events() {
    WriterEvents ev;
    dds_publication_matched_status_t pm{};
    if (ok(dds_get_publication_matched_status(e_.handle(), &pm))) {
      ev.matched_current = static_cast<int32_t>(pm.current_count);
      ev.matched_change = pm.current_count_change;
    }
    dds_offered_deadline_missed_status_t dm{};
    if (ok(dds_get_offered_deadline_missed_status(e_.handle(), &dm)))
      ev.deadline_missed_change = static_cast<uint32_t>(dm.total_count_change);
    dds_liveliness_lost_status_t ll{};
    if (ok(dds_get_liveliness_lost_status(e_.handle(), &ll)))
      ev.liveliness_lost_change = static_cast<uint32_t>(ll.total_count_change);
    return ev;
  }

  /// Readers matched now (without resetting the change counters).
  int32_t matched() const {
    dds_publication_matched_status_t pm{};
    dds_return_t rc = dds_get_publication_matched_status(e_.handle(), &pm);
    return ok(rc) ? static_cast<int32_t>(pm.current_count) : 0;
  }

  dds_entity_t handle() const { return e_.handle(); }
  const std::string& topic_name() const { return topic_.name(); }
  uint64_t errors() const { return errors_; }
  dds_return_t last_rc() const { return last_rc_; }

 private:
  Topic<T> topic_;
  Entity e_;
  std::unique_ptr<Topic<T>> ros2_topic_;  // only with ros2_names
  Entity ros2_;
  uint64_t errors_{0};
  dds_return_t last_rc_{0};
};

/// Counts of the status events a reader can see (each poll returns the change since the last).
struct ReaderEvents {
  int32_t matched_current{0};  ///< writers matched now
  int32_t matched_change{0};
  uint32_t deadline_missed_change{0};  ///< deadlines missed since the last poll
  int32_t alive_count{0};              ///< writers alive now
  int32_t alive_change{0};
  int32_t not_alive_count{0};  ///< matched writers whose lease expired
  int32_t not_alive_change{0};
  uint32_t sample_lost_change{0};
};

template <class T>
class Reader {
 public:
  /// listener_qos: ask for no deadline/lease (match any writer), keeping `depth` samples; for tools.
  Reader(const Participant& pp, const std::string& topic, Profile profile, const QosConfig& cfg,
         bool listener_qos = false, int32_t depth = 1)
      : topic_(pp, topic) {
    Qos q = listener_qos ? make_listener_qos(profile, cfg, depth) : make_qos(profile, cfg);
    e_ = Entity(pp.check_access(dds_create_reader(pp.handle(), topic_.handle(), q.get(), nullptr),
                                "dds_create_reader", topic));
    check(dds_set_status_mask(e_.handle(), DDS_SUBSCRIPTION_MATCHED_STATUS |
                                               DDS_REQUESTED_DEADLINE_MISSED_STATUS |
                                               DDS_LIVELINESS_CHANGED_STATUS | DDS_SAMPLE_LOST_STATUS |
                                               DDS_DATA_AVAILABLE_STATUS),
          "dds_set_status_mask");
    cond_ = Entity(check(dds_create_readcondition(e_.handle(), DDS_ANY_STATE), "dds_create_readcondition"));
    ws_ = Entity(check(dds_create_waitset(pp.handle()), "dds_create_waitset"));
    check(dds_waitset_attach(ws_.handle(), cond_.handle(), 0), "dds_waitset_attach");
  }

  /// Takes every available sample and keeps the newest valid one in `out`; true when
  /// there was one. `info` (optional) receives its sample info. Never throws.
  bool take_latest(Owned<T>& out, dds_sample_info_t* info = nullptr) {
    bool got = false;
    for (;;) {
      void* p = &scratch_.get();
      dds_sample_info_t si{};
      const dds_return_t n = dds_take(e_.handle(), &p, &si, 1, 1);
      if (n <= 0) {
        if (n < 0) ++errors_;
        break;
      }
      if (!si.valid_data) continue;
      out.swap(scratch_);
      if (info != nullptr) *info = si;
      got = true;
    }
    return got;
  }

  /// Takes every available sample and calls f(const T&, const dds_sample_info_t&) for each
  /// valid one, oldest first. Returns how many. Never throws (f must not either).
  template <class F>
  int take_each(F&& f) {
    int count = 0;
    for (;;) {
      constexpr int kBatch = 16;
      void* buf[kBatch] = {};
      dds_sample_info_t si[kBatch];
      const dds_return_t n = dds_take(e_.handle(), buf, si, kBatch, kBatch);
      if (n <= 0) {
        if (n < 0) ++errors_;
        break;
      }
      for (int i = 0; i < n; ++i) {
        if (si[i].valid_data) {
          f(*static_cast<const T*>(buf[i]), si[i]);
          ++count;
        }
      }
      dds_return_loan(e_.handle(), buf, n);
      if (n < kBatch) break;
    }
    return count;
  }

  /// Blocks until data is available or the timeout passes; true when data is there.
  bool wait(std::chrono::nanoseconds timeout) {
    dds_attach_t x{};
    return dds_waitset_wait(ws_.handle(), &x, 1, timeout.count()) > 0;
  }

  ReaderEvents poll_events() {
    ReaderEvents ev;
    dds_subscription_matched_status_t sm{};
    if (ok(dds_get_subscription_matched_status(e_.handle(), &sm))) {
      ev.matched_current = static_cast<int32_t>(sm.current_count);
      ev.matched_change = sm.current_count_change;
    }
    dds_requested_deadline_missed_status_t dm{};
    if (ok(dds_get_requested_deadline_missed_status(e_.handle(), &dm)))
      ev.deadline_missed_change = static_cast<uint32_t>(dm.total_count_change);
    dds_liveliness_changed_status_t lc{};
    if (ok(dds_get_liveliness_changed_status(e_.handle(), &lc))) {
      ev.alive_count = static_cast<int32_t>(lc.alive_count);
      ev.alive_change = lc.alive_count_change;
      ev.not_alive_count = static_cast<int32_t>(lc.not_alive_count);
      ev.not_alive_change = lc.not_alive_count_change;
    }
    dds_sample_lost_status_t sl{};
    if (ok(dds_get_sample_lost_status(e_.handle(), &sl)))
      ev.sample_lost_change = static_cast<uint32_t>(sl.total_count_change);
    return ev;
  }

  /// The read condition, to attach to a service's own WaitSet.
  dds_entity_t data_condition() const { return cond_.handle(); }
  dds_entity_t handle() const { return e_.handle(); }
  const std::string& topic_name() const { return topic_.name(); }
  uint64_t errors() const { return errors_; }

 private:
  Topic<T> topic_;
  Entity e_;
  Entity cond_;
  Entity ws_;
  Owned<T> scratch_;
  uint64_t errors_{0};
};

/// Nanoseconds of CLOCK_REALTIME, for stamp_ns fields.
int64_t now_ns();

}  // namespace cohelm::dds
