#pragma once
// The DDS type support every endpoint of the system is made with.
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <mutex>

namespace hyq::runtime {

// A generated type whose key is computed one sample at a time. Fast DDS-Gen's
// getKey serialises into a buffer (and an MD5 state) of the type object, and a
// participant gives one type object to all its endpoints of a topic: a process
// that writes and reads a keyed topic (status, lockstep progress) would
// otherwise compute two keys in one buffer at once, in two threads.
template <class PubSub>
class SerialKeyType final : public PubSub {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return PubSub::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

template <class PubSub>
eprosima::fastdds::dds::TypeSupport type_support() {
  return eprosima::fastdds::dds::TypeSupport(new SerialKeyType<PubSub>());
}

}  // namespace hyq::runtime
