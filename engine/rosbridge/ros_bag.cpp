// Compiled as C++17 (ROS 1's generated messages). A reader of the ROS bag 2.0 format
// (http://wiki.ros.org/Bags/Format/2.0): records of a header (name=value fields) and data;
// chunks hold connection and message records, compressed with LZ4 (roslz4) or BZ2.
#include "engine/rosbridge/ros_bag.h"

#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/rosbridge/ros_messages.h"

#include <bzlib.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <map>
#include <memory>
#include <ros/exception.h>
#include <ros/serialization.h>
#include <roslz4/lz4s.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pomeseg::rosbridge {
namespace {

/// The allocator of messages read from a bag. roscpp resizes an array to the length its message claims before it
/// checks that the bytes are there, so four bytes of a corrupt file could ask for gigabytes; with this allocator any
/// single allocation above the budget of the message being read (kBytesPerWireByte per byte of it, which every real
/// message stays well within: an array element takes at least one byte on the wire, and no element type here is
/// more than 8 times its smallest wire size) throws ArrayPastTheMessage instead. Outside a MessageAllocationBudget
/// there is no limit. Threading: the budget is per thread.
template <class T>
struct BoundedMessageAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = BoundedMessageAllocator<U>;
  };

  BoundedMessageAllocator() = default;
  template <class U>
  BoundedMessageAllocator(const BoundedMessageAllocator<U>& /*other*/) {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t n) { std::allocator<T>().deallocate(p, n); }

  template <class U>
  bool operator==(const BoundedMessageAllocator<U>& /*other*/) const {
    return true;
  }
  template <class U>
  bool operator!=(const BoundedMessageAllocator<U>& /*other*/) const {
    return false;
  }
};

/// What a bounded allocation throws (a ros::Exception, so the reader reports it as a malformed message).
class ArrayPastTheMessage : public ros::Exception {
 public:
  explicit ArrayPastTheMessage(std::size_t bytes)
      : ros::Exception("an array of " + std::to_string(bytes) + " bytes claimed, more than the message holds") {}
};

/// While alive, bounded allocations on this thread may take at most kBytesPerWireByte × `messageBytes` (+ 256)
/// bytes each.
class MessageAllocationBudget {
 public:
  static constexpr std::size_t kBytesPerWireByte = 8;

  explicit MessageAllocationBudget(std::size_t messageBytes) : previous_(limit()) {
    limit() = kBytesPerWireByte * messageBytes + 256;
  }
  ~MessageAllocationBudget() { limit() = previous_; }
  MessageAllocationBudget(const MessageAllocationBudget&) = delete;
  MessageAllocationBudget& operator=(const MessageAllocationBudget&) = delete;

  /// The current thread's limit in bytes (0: none).
  static std::size_t& limit() {
    thread_local std::size_t bytes = 0;
    return bytes;
  }

 private:
  std::size_t previous_;
};

template <class T>
T* BoundedMessageAllocator<T>::allocate(std::size_t n) {
  const std::size_t limit = MessageAllocationBudget::limit();
  if (limit != 0 && n > limit / sizeof(T)) {
    throw ArrayPastTheMessage(n * sizeof(T));
  }
  return std::allocator<T>().allocate(n);
}

/// A message type read from a file: `Message<sensor_msgs::Image_>`.
template <template <class> class MessageTemplate>
using BoundedMessage = MessageTemplate<BoundedMessageAllocator<void>>;

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint8_t kMessageData = 0x02;
constexpr std::uint8_t kChunk = 0x05;
constexpr std::uint8_t kConnection = 0x07;
constexpr std::uint32_t kMaxRecord = 1U << 30;  // 1 GiB: larger is a corrupt length

struct Connection {
  std::string topic;
  std::string type;
  std::string md5;
};

using Fields = std::map<std::string, std::string>;

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

/// A header's (or connection header's) name=value fields.
Fields parseFields(const std::uint8_t* p, std::size_t size, const std::string& where) {
  Fields fields;
  std::size_t at = 0;
  while (at < size) {
    if (size - at < 4) {
      throw RosError(where + ": a header field is cut short");
    }
    const std::uint32_t len = u32(p + at);
    at += 4;
    if (len > size - at) {
      throw RosError(where + ": a header field runs past its record");
    }
    const std::string field(reinterpret_cast<const char*>(p + at), len);
    at += len;
    const auto eq = field.find('=');
    if (eq == std::string::npos) {
      throw RosError(where + ": a header field has no '='");
    }
    fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return fields;
}

std::uint32_t fieldU32(const Fields& f, const char* name, const std::string& where) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 4) {
    throw RosError(where + ": the record has no 4-byte '" + std::string(name) + "'");
  }
  return u32(reinterpret_cast<const std::uint8_t*>(it->second.data()));
}

template <typename M>
M deserialize(const std::uint8_t* data, std::uint32_t size, const Connection& c, const std::string& where) {
  if (c.md5 != ros::message_traits::MD5Sum<M>::value() && c.md5 != "*") {
    throw RosError(where + ": topic " + c.topic + " has type " + c.type + " with MD5 " + c.md5 + ", expected " +
                   ros::message_traits::MD5Sum<M>::value());
  }
  M message;
  try {
    const MessageAllocationBudget budget(size);  // a corrupt array length cannot ask for more than the bytes justify
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data), size);
    ros::serialization::deserialize(stream, message);
  } catch (const ros::Exception& e) {
    throw RosError(where + ": malformed " + c.type + " on " + c.topic + " (" + e.what() + ")");
  }
  return message;
}

/// tf2_msgs/TFMessage is `geometry_msgs/TransformStamped[] transforms`: on the wire, exactly a serialised vector of
/// TransformStamped (Debian 12 packages no tf2_msgs headers). Its MD5 is checked like every other type's.
constexpr const char* kTfMessageMd5 = "94810edda583a504dfda3829e70d7eec";
using BagTransformStamped = BoundedMessage<geometry_msgs::TransformStamped_>;
using BagTfMessage = std::vector<BagTransformStamped, BoundedMessageAllocator<BagTransformStamped>>;

/// A string of a bounded message as a std::string.
template <class Text>
std::string text(const Text& t) {
  return {t.begin(), t.end()};
}

BagTfMessage deserializeTfMessage(const std::uint8_t* data, std::uint32_t size, const Connection& c,
                                  const std::string& where) {
  if (c.md5 != kTfMessageMd5 && c.md5 != "*") {
    throw RosError(where + ": topic " + c.topic + " has type " + c.type + " with MD5 " + c.md5 + ", expected " +
                   kTfMessageMd5);
  }
  BagTfMessage transforms;
  try {
    const MessageAllocationBudget budget(size);
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data), size);
    ros::serialization::deserialize(stream, transforms);
  } catch (const std::exception& e) {
    throw RosError(where + ": topic " + c.topic + ": malformed " + c.type + " (" + e.what() + ")");
  }
  return transforms;
}

double stampOf(const ros::Time& header, double bagTime) {
  return header.isZero() ? bagTime : header.toSec();
}

class Reader {
 public:
  Reader(std::string file, const BagVisitor& visitor) : file_(std::move(file)), visitor_(visitor) {}

  /// Every record of [p, p + size) (the file after the magic, or a decompressed chunk).
  void records(const std::uint8_t* p, std::size_t size, std::size_t base) {
    std::size_t at = 0;
    while (at < size) {
      const std::string where = file_ + " (byte " + std::to_string(base + at) + ")";
      if (size - at < 4) {
        throw RosError(where + ": truncated record");
      }
      const std::uint32_t headerLen = u32(p + at);
      if (headerLen > kMaxRecord || headerLen > size - at - 4) {
        throw RosError(where + ": truncated (a record header runs past the end)");
      }
      const Fields header = parseFields(p + at + 4, headerLen, where);
      std::size_t dataAt = at + 4 + headerLen;
      if (size - dataAt < 4) {
        throw RosError(where + ": truncated record (no data length)");
      }
      const std::uint32_t dataLen = u32(p + dataAt);
      dataAt += 4;
      if (dataLen > kMaxRecord || dataLen > size - dataAt) {
        throw RosError(where + ": truncated (a record's data runs past the end)");
      }
      const auto op = header.find("op");
      if (op == header.end() || op->second.size() != 1) {
        throw RosError(where + ": a record without an op code");
      }
      handle(static_cast<std::uint8_t>(op->second[0]), header, p + dataAt, dataLen, base + dataAt, where);
      at = dataAt + dataLen;
    }
  }

 private:
  void handle(std::uint8_t op, const Fields& header, const std::uint8_t* data, std::uint32_t size, std::size_t base,
              const std::string& where) {
    if (op == kConnection) {
      const Fields c = parseFields(data, size, where);
      Connection conn;
      const auto topic = header.find("topic");
      conn.topic = topic != header.end() ? topic->second : (c.count("topic") != 0U ? c.at("topic") : std::string());
      conn.type = c.count("type") != 0U ? c.at("type") : std::string();
      conn.md5 = c.count("md5sum") != 0U ? c.at("md5sum") : std::string();
      connections_[fieldU32(header, "conn", where)] = conn;
    } else if (op == kChunk) {
      const auto compression = header.find("compression");
      const std::uint32_t uncompressed = fieldU32(header, "size", where);
      if (uncompressed > kMaxRecord) {
        throw RosError(where + ": a chunk claims " + std::to_string(uncompressed) + " bytes");
      }
      const std::string kind = compression != header.end() ? compression->second : "none";
      if (kind == "none") {
        records(data, size, base);
        return;
      }
      // LZ4 expands at most 255 times (a match adds at most 255 bytes per byte of its length); BZ2's bound is far
      // looser, so a chunk's claim must also fit the memory ceiling before its buffer is allocated.
      if (kind == "lz4" && uncompressed > 255ULL * size + 64) {
        throw RosError(where + ": an lz4 chunk of " + std::to_string(size) + " bytes claims " +
                       std::to_string(uncompressed) + " (more than LZ4 can expand to)");
      }
      try {
        core::refuseAboveMemoryCeiling(uncompressed, where,
                                       "a " + kind + " chunk of " + std::to_string(uncompressed) + " bytes");
      } catch (const core::InputError& e) {
        throw RosError(e.what());
      }
      std::vector<std::uint8_t> out(uncompressed);
      unsigned int outSize = uncompressed;
      int rc = 0;
      if (kind == "lz4") {
        rc = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size,
                                         reinterpret_cast<char*>(out.data()), &outSize);
        rc = rc == ROSLZ4_OK ? 0 : 1;
      } else if (kind == "bz2") {
        rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &outSize,
                                        reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size, 0, 0);
        rc = rc == BZ_OK ? 0 : 1;
      } else {
        throw RosError(where + ": unknown chunk compression '" + kind + "'");
      }
      if (rc != 0 || outSize != uncompressed) {
        throw RosError(where + ": a " + kind + " chunk does not decompress (truncated or corrupt)");
      }
      records(out.data(), out.size(), 0);
    } else if (op == kMessageData) {
      const std::uint32_t conn = fieldU32(header, "conn", where);
      const auto connection = connections_.find(conn);
      if (connection == connections_.end()) {
        throw RosError(where + ": a message on connection " + std::to_string(conn) + " before its connection record");
      }
      const auto time = header.find("time");
      if (time == header.end() || time->second.size() != 8) {
        throw RosError(where + ": a message without its 8-byte time");
      }
      const auto* t = reinterpret_cast<const std::uint8_t*>(time->second.data());
      message(connection->second, static_cast<double>(u32(t)) + 1e-9 * u32(t + 4), data, size, where);
    }
    // Bag header, index data and chunk info records only serve random access: skipped.
  }

  void message(const Connection& c, double time, const std::uint8_t* data, std::uint32_t size,
               const std::string& where) {
    if (c.type == "sensor_msgs/Image" && visitor_.image) {
      BagImage image = imageOf(c.topic, deserialize<BoundedMessage<sensor_msgs::Image_>>(data, size, c, where));
      image.stamp = image.stamp > 0.0 ? image.stamp : time;  // no header stamp: the bag's time
      visitor_.image(image);
    } else if (c.type == "sensor_msgs/CameraInfo" && visitor_.cameraInfo) {
      visitor_.cameraInfo(
          cameraInfoOf(c.topic, deserialize<BoundedMessage<sensor_msgs::CameraInfo_>>(data, size, c, where)));
    } else if (c.type == "sensor_msgs/JointState" && visitor_.jointState) {
      const auto m = deserialize<BoundedMessage<sensor_msgs::JointState_>>(data, size, c, where);
      BagJointState joints{c.topic, stampOf(m.header.stamp, time), {}, {m.position.begin(), m.position.end()}};
      for (const auto& name : m.name) {
        joints.names.push_back(text(name));
      }
      visitor_.jointState(joints);
    } else if ((c.type == "tf2_msgs/TFMessage" || c.type == "tf/tfMessage") && visitor_.tf) {
      for (const auto& t : deserializeTfMessage(data, size, c, where)) {
        const auto& q = t.transform.rotation;
        const auto& v = t.transform.translation;
        visitor_.tf({c.topic, text(t.header.frame_id), text(t.child_frame_id), {v.x, v.y, v.z}, {q.x, q.y, q.z, q.w}});
      }
    } else if (c.type == "geometry_msgs/Transform" && visitor_.transform) {
      const auto m = deserialize<BoundedMessage<geometry_msgs::Transform_>>(data, size, c, where);
      visitor_.transform({c.topic,
                          {m.translation.x, m.translation.y, m.translation.z},
                          {m.rotation.x, m.rotation.y, m.rotation.z, m.rotation.w}});
    } else if (c.type == "std_msgs/Float32" && visitor_.value) {
      visitor_.value(
          {c.topic, static_cast<double>(deserialize<BoundedMessage<std_msgs::Float32_>>(data, size, c, where).data)});
    } else if (c.type == "std_msgs/Float64" && visitor_.value) {
      visitor_.value({c.topic, deserialize<BoundedMessage<std_msgs::Float64_>>(data, size, c, where).data});
    }
  }

  std::string file_;
  const BagVisitor& visitor_;
  std::map<std::uint32_t, Connection> connections_;
};

}  // namespace

namespace {

/// The file mapped read-only (a recording can be gigabytes: its pages are read as the records are).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
      throw RosError(path + ": cannot open (" + std::strerror(errno) + ")");
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw RosError(path + ": not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        ::close(fd_);
        throw RosError(path + ": cannot map (" + std::strerror(errno) + ")");
      }
      data_ = static_cast<const std::uint8_t*>(p);
      (void)::madvise(p, size_, MADV_SEQUENTIAL);
    }
  }
  ~MappedFile() {
    if (data_ != nullptr) {
      ::munmap(const_cast<std::uint8_t*>(data_), size_);
    }
    ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  [[nodiscard]] const std::uint8_t* data() const { return data_; }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  int fd_ = -1;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

void readBag(const std::string& path, const BagVisitor& visitor) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw RosError(path + ": no such file");
  }
  const MappedFile file(path);
  const std::size_t magic = sizeof kMagic - 1;
  if (file.size() < magic || std::memcmp(file.data(), kMagic, magic) != 0) {
    throw RosError(path + ": not a ROS 1 bag (no '#ROSBAG V2.0' line)");
  }
  Reader reader(path, visitor);
  reader.records(file.data() + magic, file.size() - magic, magic);
}

}  // namespace pomeseg::rosbridge
