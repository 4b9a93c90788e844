#include "campaign/farm.hpp"

// the C API only: MPI's deprecated C++ bindings would need their own library
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <future>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "campaign/case_memory.hpp"
#include "campaign/case_wire.hpp"

namespace toughness::studies::farm {

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  if (MPI_Get_library_version(text, &length) != MPI_SUCCESS) return "unknown MPI";
  std::string v(text, static_cast<std::size_t>(length));
  return v.substr(0, v.find_first_of(",\n"));  // the first clause: the library and its version
}

/// MPI for the life of the object: MPI_Init_thread at construction, MPI_Finalize at destruction.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// Rank 0's side. Construction collects every other rank's slot count; start() sends them the context;
/// finish() (or the destructor) tells them to stop with an exit code.
class Dispatcher final : public CaseFarm {
 public:
  Dispatcher(Session& session, int local_slots);
  ~Dispatcher() override;
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  int slots() const override;
  void start(const nlohmann::json& context) override;
  CaseFunction solver(CaseFunction local) override;
  FarmStats stats() const override;
  void finish(int exit_code);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

using nlohmann::json;

namespace {

enum Tag : int { kContext = 1, kCase = 2, kStop = 3, kResult = 4 };

struct Message {
  int peer = 0, tag = 0;
  Bytes bytes;
};

/// Starts sending `m` without waiting for the receiver (a blocking send of a large message waits for
/// the receiver to post its receive, and two ranks sending to each other at once would wait forever).
MPI_Request start_send(const Message& m) {
  if (m.bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    std::fprintf(stderr, "error: a message of %zu bytes is too large for the task farm\n", m.bytes.size());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Isend(m.bytes.data(), static_cast<int>(m.bytes.size()), MPI_BYTE, m.peer, m.tag, MPI_COMM_WORLD, &request);
  return request;
}

/// The next message from `source` (MPI_ANY_SOURCE for any) with tag `tag` (MPI_ANY_TAG), if one waits.
bool receive(int source, int tag, Message& out) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  out.peer = st.MPI_SOURCE;
  out.tag = st.MPI_TAG;
  out.bytes.resize(static_cast<std::size_t>(count));
  MPI_Recv(out.bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

Bytes int_bytes(int v) {
  Bytes b(sizeof v);
  std::memcpy(b.data(), &v, sizeof v);
  return b;
}

int bytes_int(const Bytes& b) {
  int v = 2;
  if (b.size() == sizeof v) std::memcpy(&v, b.data(), sizeof v);
  return v;
}

}  // namespace

Session::Session() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library does not support MPI_THREAD_SERIALIZED, which the task farm needs");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() { MPI_Finalize(); }

namespace {

/// The one thread of a rank that calls MPI: sends what is queued, hands every message received to
/// `on_message`, and ends once asked to and nothing is left to send.
class PostOffice {
 public:
  using Handler = std::function<void(Message&&)>;
  PostOffice(int source, Handler on_message) : source_(source), on_message_(std::move(on_message)) {}
  ~PostOffice() { close(); }

  void start() {
    thread_ = std::thread([this] { loop(); });
  }
  void post(Message m) {
    std::lock_guard lock(mutex_);
    out_.push_back(std::move(m));
    posted_.notify_one();
  }
  /// Sends what is queued, then stops the thread.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
      posted_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }

 private:
  struct Sending {
    Message m;
    MPI_Request request = MPI_REQUEST_NULL;
  };

  /// Starts the queued sends; true when there were any.
  bool send_queued() {
    std::deque<Message> out;
    {
      std::lock_guard lock(mutex_);
      out.swap(out_);
    }
    for (auto& m : out) {
      sending_.push_back({std::move(m), MPI_REQUEST_NULL});
      sending_.back().request = start_send(sending_.back().m);
    }
    return !out.empty();
  }
  /// Drops the sends that completed; true when one did.
  bool finish_sends() {
    const auto before = sending_.size();
    sending_.remove_if([](Sending& s) {
      int done = 0;
      MPI_Test(&s.request, &done, MPI_STATUS_IGNORE);
      return done != 0;
    });
    return sending_.size() != before;
  }

  /// Polls for messages, sleeping between polls while nothing happens: 50 us at first, doubling to 1 ms,
  /// so that a busy farm answers at once and an idle rank costs no core; a message to send wakes it, and
  /// a send in progress keeps the polls at 20 us.
  void loop() {
    int pause_us = 50;
    for (;;) {
      bool closing = false;
      {
        std::lock_guard lock(mutex_);
        closing = closing_ && out_.empty();
      }
      bool busy = send_queued();
      busy = finish_sends() || busy;
      Message in;
      if (receive(source_, MPI_ANY_TAG, in)) {
        on_message_(std::move(in));
        busy = true;
      }
      if (closing && sending_.empty() && !busy) return;
      if (busy) {
        pause_us = 50;
        continue;
      }
      // a large message moves in fragments, each needing the sender's progress: poll fast until it is out
      if (!sending_.empty()) pause_us = 20;
      std::unique_lock lock(mutex_);
      posted_.wait_for(lock, std::chrono::microseconds(pause_us), [&] { return !out_.empty() || closing_; });
      pause_us = sending_.empty() ? std::min(pause_us * 2, 1000) : 20;
    }
  }

  const int source_;
  const Handler on_message_;
  std::mutex mutex_;
  std::condition_variable posted_;
  std::deque<Message> out_;
  std::list<Sending> sending_;  ///< started, not yet complete (a list: the buffers must not move)
  bool closing_ = false;
  std::thread thread_;
};

struct Reply {
  CaseResult result;
  double solve_seconds = 0.0;
  std::size_t bytes = 0;  ///< of the message
};

}  // namespace

struct Dispatcher::State {
  explicit State(int local) : local_slots(local), free_local(local) {}
  int local_slots = 0;
  std::vector<int> slot_rank;  ///< the rank of each remote slot
  std::mutex mutex;
  std::condition_variable freed;
  int free_local = 0;
  std::vector<int> free_remote;  ///< remote slots not in use
  std::uint64_t next_tag = 1;
  std::map<std::uint64_t, std::promise<Reply>> waiting;
  std::unique_ptr<PostOffice> post;
  bool finished = false;
  FarmStats stats;

  void on_result(Message&& m) {
    std::uint64_t tag = 0;
    Reply reply;
    reply.bytes = m.bytes.size();
    try {
      reply.result = decode_result(m.bytes, tag, reply.solve_seconds);
    } catch (const WireError& e) {
      std::fprintf(stderr, "error: task farm: rank %d sent %s\n", m.peer, e.what());
      MPI_Abort(MPI_COMM_WORLD, 3);
    }
    std::lock_guard lock(mutex);
    const auto it = waiting.find(tag);
    if (it == waiting.end()) return;
    it->second.set_value(std::move(reply));
    waiting.erase(it);
  }
};

Dispatcher::Dispatcher(Session& session, int local_slots) : state_(std::make_unique<State>(std::max(0, local_slots))) {
  std::vector<int> counts(static_cast<std::size_t>(session.size()), 0);
  int mine = 0;
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  for (int r = 1; r < session.size(); ++r)
    for (int k = 0; k < counts[static_cast<std::size_t>(r)]; ++k) {
      state_->free_remote.push_back(static_cast<int>(state_->slot_rank.size()));
      state_->slot_rank.push_back(r);
    }
  std::reverse(state_->free_remote.begin(), state_->free_remote.end());
  state_->stats.ranks = session.size();
  state_->stats.remote_slots = static_cast<int>(state_->slot_rank.size());
  state_->stats.slots = state_->local_slots + state_->stats.remote_slots;
  state_->post = std::make_unique<PostOffice>(MPI_ANY_SOURCE, [s = state_.get()](Message&& m) {
    if (m.tag == kResult) s->on_result(std::move(m));
  });
  state_->post->start();
}

Dispatcher::~Dispatcher() { finish(2); }

int Dispatcher::slots() const { return state_->stats.slots; }

void Dispatcher::start(const json& context) {
  const std::string text = context.dump();
  for (int r = 1; r < state_->stats.ranks; ++r) state_->post->post({r, kContext, Bytes(text.begin(), text.end())});
}

CaseFunction Dispatcher::solver(CaseFunction local) {
  const core::Exec local_exec{core::Backend::host,
                              std::max(1, core::available_threads() / std::max(1, state_->local_slots))};
  return [s = state_.get(), local = std::move(local), local_exec](const CaseSpec& c, const core::Exec&) {
    std::unique_lock lock(s->mutex);
    s->freed.wait(lock, [&] { return s->free_local > 0 || !s->free_remote.empty(); });
    if (s->free_local > 0) {
      --s->free_local;
      lock.unlock();
      struct Release {
        State* s;
        ~Release() {
          std::lock_guard l(s->mutex);
          ++s->free_local;
          s->freed.notify_one();
        }
      } release{s};
      return local(c, local_exec);
    }
    const int slot = s->free_remote.back();
    s->free_remote.pop_back();
    const std::uint64_t tag = s->next_tag++;
    std::future<Reply> reply = s->waiting[tag].get_future();
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    s->post->post({s->slot_rank[static_cast<std::size_t>(slot)], kCase, encode_case(c, tag)});
    Reply r = reply.get();
    const double round_trip = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    s->free_remote.push_back(slot);
    ++s->stats.remote_cases;
    s->stats.overhead_seconds += std::max(0.0, round_trip - r.solve_seconds);
    s->stats.result_bytes += static_cast<double>(r.bytes);
    s->freed.notify_one();
    return std::move(r.result);
  };
}

void Dispatcher::finish(int exit_code) {
  if (state_->finished) return;
  state_->finished = true;
  for (int r = 1; r < state_->stats.ranks; ++r) state_->post->post({r, kStop, int_bytes(exit_code)});
  state_->post->close();
}

FarmStats Dispatcher::stats() const {
  std::lock_guard lock(state_->mutex);
  return state_->stats;
}

namespace {

/// A worker rank's solvers: `slots` threads taking the cases rank 0 sends, each result posted back.
class Solvers {
 public:
  Solvers(PostOffice& post, int slots) : post_(post), slots_(slots) {}
  ~Solvers() { stop(); }

  void start(CaseFunction fn) {
    fn_ = std::move(fn);
    const core::Exec exec{core::Backend::host, std::max(1, core::available_threads() / slots_)};
    for (int k = 0; k < slots_; ++k) threads_.emplace_back([this, exec] { work(exec); });
  }
  void add(CaseSpec c, std::uint64_t tag) {
    std::lock_guard lock(mutex_);
    queue_.push_back({std::move(c), tag});
    ready_.notify_one();
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (auto& t : threads_) t.join();
    threads_.clear();
  }

 private:
  struct Job {
    CaseSpec c;
    std::uint64_t tag = 0;
  };
  void work(const core::Exec& exec) {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      const auto t0 = std::chrono::steady_clock::now();
      const CaseMemory memory;
      CaseResult r = solve_guarded(job.c, exec, fn_);
      r.peak_memory = memory.peak_bytes();
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      post_.post({0, kResult, encode_result(r, job.tag, seconds)});
    }
  }
  PostOffice& post_;
  const int slots_;
  CaseFunction fn_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace

namespace {

/// A rank other than 0: offers `slots` slots (0: one per available thread), solves the cases it is sent
/// with the function `make` builds, and returns the exit code rank 0 finishes with.
int serve(int slots, const CaseFunctionFactory& make) {
  // the launcher passes Ctrl-C on to every rank: a solver finishes its case, and rank 0 sends no more
  install_interrupt_handler(false);
  int mine = slots > 0 ? slots : core::available_threads();
  MPI_Gather(&mine, 1, MPI_INT, nullptr, 0, MPI_INT, 0, MPI_COMM_WORLD);
  std::mutex mutex;
  std::condition_variable stopped;
  std::optional<int> code;
  std::unique_ptr<Solvers> solvers;
  PostOffice post(0, [&](Message&& m) {
    if (m.tag == kContext) {
      solvers->start(make(json::parse(std::string(m.bytes.begin(), m.bytes.end()))));
    } else if (m.tag == kCase) {
      std::uint64_t tag = 0;
      try {
        CaseSpec c = decode_case(m.bytes, tag);
        solvers->add(std::move(c), tag);
      } catch (const WireError& e) {
        std::fprintf(stderr, "error: task farm: rank 0 sent %s\n", e.what());
        MPI_Abort(MPI_COMM_WORLD, 3);
      }
    } else if (m.tag == kStop) {
      std::lock_guard lock(mutex);
      code = bytes_int(m.bytes);
      stopped.notify_all();
    }
  });
  solvers = std::make_unique<Solvers>(post, mine);
  post.start();
  {
    std::unique_lock lock(mutex);
    stopped.wait(lock, [&] { return code.has_value(); });
  }
  solvers->stop();
  post.close();
  return *code;
}

}  // namespace

int run_as_farm(int jobs, const CaseFunctionFactory& make, const FarmCommand& rank0) {
  if (launched_size() <= 1) return rank0(nullptr);
  Session session;
  if (session.rank() != 0) return serve(jobs, make);
  Dispatcher farm(session, jobs > 0 ? jobs : core::available_threads());
  const int code = rank0(&farm);  // an exception ends the others with exit 2 (the destructor)
  farm.finish(code);
  return code;
}

}  // namespace toughness::studies::farm
