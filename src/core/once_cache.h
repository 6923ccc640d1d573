#pragma once
// A small cache of values that are costly to compute (the set's fits), each computed once: a
// caller that finds its key still being computed waits for that value instead of computing it a
// second time beside it. The computation runs isolated in TBB's arena, so the computing thread,
// while it waits for its own parallel loops, cannot take up another task that would wait for
// the same key (and so for itself).

#include <cstddef>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <tbb/task_arena.h>
#include <utility>
#include <vector>

namespace j4d {

template <class Key, class Value>
class OnceCache {
  public:
    /// Keeps the `capacity` most recently added keys.
    explicit OnceCache(size_t capacity) : m_capacity(capacity) {}

    /// The value for `key` (keys compared by same(a, b)), from make() the first time. If make()
    /// throws, its callers get the exception and the key is not kept.
    template <class Same, class Make>
    std::shared_ptr<const Value> get(const Key& key, const Same& same, const Make& make) {
        std::optional<std::promise<std::shared_ptr<const Value>>> mine;  // when it is ours to compute
        Shared value;
        {
            std::lock_guard lock(m_mutex);
            for (const auto& [k, v] : m_entries)
                if (same(k, key)) {
                    value = v;
                    break;
                }
            if (!value.valid()) {
                value = mine.emplace().get_future().share();
                m_entries.emplace_back(key, value);
                if (m_entries.size() > m_capacity) m_entries.erase(m_entries.begin());
            }
        }
        if (!mine) return value.get();  // waits while another thread computes it
        try {
            std::shared_ptr<const Value> made;
            tbb::this_task_arena::isolate([&] { made = std::make_shared<const Value>(make()); });
            mine->set_value(std::move(made));
        } catch (...) {
            {
                std::lock_guard lock(m_mutex);
                for (auto it = m_entries.begin(); it != m_entries.end(); ++it)
                    if (same(it->first, key)) {
                        m_entries.erase(it);
                        break;
                    }
            }
            mine->set_exception(std::current_exception());
            throw;
        }
        return value.get();
    }

  private:
    using Shared = std::shared_future<std::shared_ptr<const Value>>;
    std::mutex m_mutex;
    std::vector<std::pair<Key, Shared>> m_entries;  // the most recently added last
    size_t m_capacity;
};

}  // namespace j4d
