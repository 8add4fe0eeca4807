// Nothing may escape an OpenMP region (an exception there calls std::terminate). A loop body
// runs through FirstError::run: the first exception is kept, later iterations are skipped
// (check failed()), and rethrow() raises it on the calling thread after the region.
#pragma once

#include <atomic>
#include <exception>
#include <mutex>
#include <utility>

namespace aggfit {

class FirstError {
 public:
  template <class F>
  void run(F&& body) noexcept {
    if (failed()) return;
    try {
      std::forward<F>(body)();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      failed_ = true;
    }
  }
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr error_;
};

}  // namespace aggfit
