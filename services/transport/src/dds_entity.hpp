// Internal: RAII for DDS entities and the one conversion of dds_return_t errors.
// This directory is the only code that includes dds.h.
#pragma once

#include <dds/dds.h>

#include <string>
#include <utility>

namespace ragmop::transport::detail {

// Throws TransportError "<what>: <dds_strretcode>" when rc < 0; returns rc otherwise.
dds_return_t check(dds_return_t rc, const std::string& what);

// Owns one dds_entity_t (deleting it deletes its children, e.g. a reader's conditions).
class Entity {
public:
    Entity() = default;
    explicit Entity(dds_entity_t handle) : handle_(handle) {}
    ~Entity() { reset(); }
    Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
    Entity& operator=(Entity&& other) noexcept {
        if (this != &other) {
            reset();
            handle_ = std::exchange(other.handle_, 0);
        }
        return *this;
    }
    Entity(const Entity&) = delete;
    Entity& operator=(const Entity&) = delete;

    dds_entity_t get() const { return handle_; }
    void reset() {
        if (handle_ > 0) dds_delete(handle_);  // a failure here has no one to report to
        handle_ = 0;
    }

private:
    dds_entity_t handle_ = 0;
};

// Owns a dds_qos_t.
class Qos {
public:
    Qos() : qos_(dds_create_qos()) {}
    ~Qos() { dds_delete_qos(qos_); }
    Qos(const Qos&) = delete;
    Qos& operator=(const Qos&) = delete;
    dds_qos_t* get() const { return qos_; }

private:
    dds_qos_t* qos_;
};

}  // namespace ragmop::transport::detail
