#pragma once
// A bounded FIFO between one producer and one consumer thread (the render loop and the frame
// writer), so an animation's memory stays flat whatever its length.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

namespace j4d {

/// Items come out in the order they went in. push() blocks while `capacity` items wait;
/// after close() push() refuses (returns false) and pop() drains what is left, then returns
/// nullopt. Both sides may call close() (the consumer does when it gives up on an error).
template <class T>
class BoundedQueue {
  public:
    explicit BoundedQueue(size_t capacity) : m_capacity(capacity < 1 ? 1 : capacity) {}
    /// False if the queue was closed; the item is dropped then.
    bool push(T v) {
        std::unique_lock lock(m_mutex);
        m_notFull.wait(lock, [&] { return m_items.size() < m_capacity || m_closed; });
        if (m_closed) return false;
        m_items.push_back(std::move(v));
        m_notEmpty.notify_one();
        return true;
    }
    /// The oldest item; nullopt once the queue is closed and empty.
    std::optional<T> pop() {
        std::unique_lock lock(m_mutex);
        m_notEmpty.wait(lock, [&] { return !m_items.empty() || m_closed; });
        if (m_items.empty()) return std::nullopt;
        T v = std::move(m_items.front());
        m_items.pop_front();
        m_notFull.notify_one();
        return v;
    }
    void close() {
        std::lock_guard lock(m_mutex);
        m_closed = true;
        m_notEmpty.notify_all();
        m_notFull.notify_all();
    }
    size_t size() const {
        std::lock_guard lock(m_mutex);
        return m_items.size();
    }
    size_t capacity() const { return m_capacity; }

  private:
    size_t m_capacity;
    std::deque<T> m_items;
    bool m_closed = false;
    mutable std::mutex m_mutex;
    std::condition_variable m_notFull, m_notEmpty;
};

}  // namespace j4d
