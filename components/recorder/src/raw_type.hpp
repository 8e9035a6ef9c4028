#pragma once
// A DDS type support that keeps a sample as the bytes that travelled (CDR,
// encapsulation header included) under the name, size bound and key kind of
// the real generated type: the recorder stores payloads without decoding.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

namespace hyq::recorder {

struct RawSample {
  std::vector<std::uint8_t> bytes;
  std::uint32_t size = 0;
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // real: the generated type this stands in for (owned).
  explicit RawType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real) : real_(std::move(real)) {
    setName(real_->getName());
    m_typeSize = real_->m_typeSize;
    m_isGetKeyDefined = real_->m_isGetKeyDefined;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    auto* s = static_cast<RawSample*>(data);
    if (s->size > payload->max_size) return false;
    std::memcpy(payload->data, s->bytes.data(), s->size);
    payload->length = s->size;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    if (s->bytes.size() < payload->length) s->bytes.resize(payload->length);
    std::memcpy(s->bytes.data(), payload->data, payload->length);
    s->size = payload->length;
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<RawSample*>(data)->size; };
  }
  void* createData() override {
    auto* s = new RawSample();
    s->bytes.resize(m_typeSize);
    return s;
  }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    // keyed types (status, 2 Hz): decode into the real type for its key,
    // one at a time (its getKey has one buffer; readers of several writers
    // deliver in several threads)
    std::lock_guard<std::mutex> lock(key_mutex_);
    auto* s = static_cast<RawSample*>(data);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(s->size);
    std::memcpy(payload.data, s->bytes.data(), s->size);
    payload.length = s->size;
    void* real_data = real_->createData();
    const bool ok = real_->deserialize(&payload, real_data) && real_->getKey(real_data, handle, force_md5);
    real_->deleteData(real_data);
    return ok;
  }
  bool is_bounded() const override { return real_->is_bounded(); }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real_;
  std::mutex key_mutex_;
};

}  // namespace hyq::recorder
