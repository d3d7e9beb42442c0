// A move-only owner of one dds_entity_t. Deleting an entity deletes its children, so
// declare children after their parents (members are destroyed in reverse order).
// Not thread-safe to move while in use; the DDS calls on the handle are thread-safe.
#pragma once

#include <dds/dds.h>

#include <utility>

namespace cohelm::dds {

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h) : h_(h) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, 0);
    }
    return *this;
  }

  dds_entity_t handle() const { return h_; }
  explicit operator bool() const { return h_ > 0; }

  void reset() {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }

 private:
  dds_entity_t h_{0};
};

}  // namespace cohelm::dds
