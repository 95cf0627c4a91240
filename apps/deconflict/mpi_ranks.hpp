#pragma once
// The sweep's MPI adapter: under mpirun the encounter indices are split into contiguous slices across ranks and
// gathered on rank 0. Started by hand (or built without MPI) it is one rank and never touches MPI.
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace deconflict::app {

class Ranks {
 public:
  Ranks();
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  // This rank's contiguous slice [first, last) of n indices; the first n % size ranks take one more.
  std::uint64_t first(std::uint64_t n) const;
  std::uint64_t last(std::uint64_t n) const;

  // Concatenates every rank's bytes on rank 0, in rank order. Other ranks get an empty string.
  std::string gather(const std::string& mine) const;

  // Every rank's plain-data records on rank 0, in rank order (sent as bytes). Other ranks get none.
  template <class T>
  std::vector<T> gather(const std::vector<T>& mine) const {
    static_assert(std::is_trivially_copyable_v<T>, "records travel between ranks as bytes");
    const std::string all = gather(std::string(reinterpret_cast<const char*>(mine.data()), mine.size() * sizeof(T)));
    std::vector<T> out(all.size() / sizeof(T));
    if (!out.empty()) std::memcpy(out.data(), all.data(), out.size() * sizeof(T));
    return out;
  }

  // Every rank learns whether any rank failed (so none waits forever in a gather).
  bool anyFailed(bool failed) const;

  // Runs `step` on this rank; when it threw on any rank, every rank throws (this rank's message, else "another rank
  // failed"), so that none goes on to wait forever in a gather.
  template <class Step>
  void together(const Step& step) const {
    std::string error;
    try {
      step();
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (anyFailed(!error.empty())) throw std::runtime_error(error.empty() ? "another rank failed" : error);
  }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
};

}  // namespace deconflict::app
