#include "platform_linux/camera/v4l2_device.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace kestrel::camera {
namespace {

int xioctl(int fd, unsigned long request, void* arg) {
    int r = 0;
    do {
        r = ::ioctl(fd, request, arg);
    } while (r == -1 && errno == EINTR);
    return r;
}

std::int64_t monotonic_now_us() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace

std::string fourcc_name(std::uint32_t fourcc) {
    std::string name(4, ' ');
    for (int i = 0; i < 4; ++i)
        name[static_cast<std::size_t>(i)] = static_cast<char>((fourcc >> (8 * i)) & 0xff);
    return name;
}

bool V4l2Device::fail(const std::string& what) {
    error_ = path_ + ": " + what;
    close();
    return false;
}

bool V4l2Device::open(const std::string& path, const V4l2Format& format) {
    close();
    path_ = path;
    error_.clear();
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) {
        return fail(std::string("cannot open camera device (") + std::strerror(errno) +
                    "); is the camera plugged in and the path right?");
    }
    if (!S_ISCHR(info.st_mode)) return fail("not a device node (not a character device)");
    fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        return fail(std::string("cannot open camera device (") + std::strerror(errno) +
                    "); is the user in the 'video' group?");
    }
    v4l2_capability cap{};
    if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0)
        return fail("not a V4L2 device (VIDIOC_QUERYCAP failed)");
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) return fail("not a video capture device");
    if (!(caps & V4L2_CAP_STREAMING)) return fail("device does not support streaming I/O");

    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(format.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(format.height);
    fmt.fmt.pix.pixelformat = format.fourcc;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) {
        return fail("format " + fourcc_name(format.fourcc) + " refused (" + std::strerror(errno) +
                    ")");
    }
    if (fmt.fmt.pix.pixelformat != format.fourcc) {
        return fail("format " + fourcc_name(format.fourcc) + " not supported (driver offers " +
                    fourcc_name(fmt.fmt.pix.pixelformat) + ")");
    }
    width_ = static_cast<int>(fmt.fmt.pix.width);
    height_ = static_cast<int>(fmt.fmt.pix.height);
    bytes_per_line_ = static_cast<int>(fmt.fmt.pix.bytesperline);

    if (format.fps > 0) {
        v4l2_streamparm parm{};
        parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        parm.parm.capture.timeperframe.numerator = 1;
        parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(format.fps);
        (void)xioctl(fd_, VIDIOC_S_PARM, &parm);  // optional: some drivers have a fixed rate
    }

    v4l2_requestbuffers req{};
    req.count = static_cast<std::uint32_t>(format.buffers < 2 ? 2 : format.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2) {
        return fail("memory-mapped buffers refused");
    }
    for (std::uint32_t i = 0; i < req.count; ++i) {
        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = i;
        if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) != 0) return fail("VIDIOC_QUERYBUF failed");
        void* start = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                             static_cast<off_t>(buf.m.offset));
        if (start == MAP_FAILED)
            return fail(std::string("mmap failed (") + std::strerror(errno) + ")");
        mappings_.push_back(Mapping{start, buf.length});
        if (xioctl(fd_, VIDIOC_QBUF, &buf) != 0) return fail("VIDIOC_QBUF failed");
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) {
        return fail(std::string("VIDIOC_STREAMON failed (") + std::strerror(errno) + ")");
    }
    streaming_ = true;
    return true;
}

CaptureStatus V4l2Device::dequeue(V4l2Buffer& buffer, int timeout_ms) {
    if (fd_ < 0) {
        if (error_.empty()) error_ = path_ + ": device not open";
        return CaptureStatus::kError;
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, timeout_ms);
    if (ready == 0 || (ready < 0 && errno == EINTR)) return CaptureStatus::kTimeout;
    if (ready < 0 || (pfd.revents & (POLLERR | POLLHUP | POLLNVAL))) {
        error_ = path_ + ": device lost (poll error)";
        return CaptureStatus::kError;
    }
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
        if (errno == EAGAIN) return CaptureStatus::kTimeout;
        error_ = path_ + ": VIDIOC_DQBUF failed (" + std::strerror(errno) + ")";
        return CaptureStatus::kError;
    }
    if ((buf.flags & V4L2_BUF_FLAG_ERROR) || buf.index >= mappings_.size()) {
        ++corrupted_frames_;
        if (buf.index < mappings_.size()) (void)requeue(static_cast<int>(buf.index));
        return CaptureStatus::kTimeout;
    }
    buffer.index = static_cast<int>(buf.index);
    buffer.data = static_cast<const std::uint8_t*>(mappings_[buf.index].start);
    buffer.bytes_used = buf.bytesused;
    buffer.sequence = buf.sequence;
    if ((buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
        buffer.stamp = Timestamp::from_us(
            static_cast<std::int64_t>(buf.timestamp.tv_sec) * 1000000 + buf.timestamp.tv_usec);
    } else {
        ++non_monotonic_stamps_;  // driver without monotonic stamps: the dequeue time is late
        buffer.stamp = Timestamp::from_us(monotonic_now_us());
    }
    return CaptureStatus::kFrame;
}

bool V4l2Device::requeue(int index) {
    if (fd_ < 0 || index < 0 || static_cast<std::size_t>(index) >= mappings_.size()) return false;
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = static_cast<std::uint32_t>(index);
    return xioctl(fd_, VIDIOC_QBUF, &buf) == 0;
}

void V4l2Device::close() {
    if (fd_ >= 0 && streaming_) {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    streaming_ = false;
    for (const Mapping& m : mappings_) ::munmap(m.start, m.length);
    mappings_.clear();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

}  // namespace kestrel::camera
