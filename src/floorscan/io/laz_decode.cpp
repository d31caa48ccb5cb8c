#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "floorscan/core/error.h"
#include "floorscan/core/threads.h"
#include "floorscan/io/laz.h"

// Chunks decoded on worker threads and delivered in file order. Each worker decodes into one of
// threads + 1 slots and waits while all slots hold chunks not yet delivered, so memory stays at
// the delivered cloud plus about a chunk per thread.
namespace floorscan::io::detail {

namespace {

using Deliver = std::function<void(const laz::Record*, std::size_t)>;

struct Job {
    const std::string& path;
    const char* data;
    const std::vector<LazChunk>& chunks;
};

void decode_chunk(const Job& job, laz::ChunkDecoder& decoder, std::size_t i,
                  std::vector<laz::Record>& out) {
    const LazChunk& c = job.chunks[i];
    out.resize(c.points);
    const auto* begin = reinterpret_cast<const std::uint8_t*>(job.data) + c.offset;
    try {
        decoder.decode(begin, begin + c.bytes, c.offset, c.points, out.data());
    } catch (const laz::DecodeError& e) {
        throw FormatError("io", job.path, at_byte(e.offset()),
                          "chunk " + std::to_string(i + 1) + " of " +
                              std::to_string(job.chunks.size()) + " (" + std::to_string(c.points) +
                              " points from byte " + std::to_string(c.offset) + "): " + e.what());
    }
}

class Pipeline {
public:
    Pipeline(const Job& job, std::vector<std::unique_ptr<laz::ChunkDecoder>>& decoders)
        : job_(job), slots_(decoders.size() + 1) {
        try {
            for (auto& d : decoders) {
                laz::ChunkDecoder* decoder = d.get();
                workers_.emplace_back([this, decoder] { work(*decoder); });
            }
        } catch (...) {
            stop_and_join();  // the threads started before one could not be
            throw;
        }
    }
    ~Pipeline() { stop_and_join(); }

    void deliver_all(const Deliver& deliver) {
        for (std::size_t i = 0; i < job_.chunks.size(); ++i) {
            Slot& s = slots_[i % slots_.size()];
            {
                std::unique_lock<std::mutex> lock(mutex_);
                changed_.wait(lock, [&] { return s.ready; });
            }
            if (s.error) std::rethrow_exception(s.error);
            deliver(s.records.data(), s.records.size());
            {
                std::lock_guard<std::mutex> lock(mutex_);
                s.ready = false;
                delivered_ = i + 1;
            }
            changed_.notify_all();
        }
    }

private:
    void stop_and_join() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        changed_.notify_all();
        for (auto& t : workers_) t.join();
        workers_.clear();
    }

    struct Slot {
        std::vector<laz::Record> records;
        std::exception_ptr error;
        bool ready = false;
    };

    void work(laz::ChunkDecoder& decoder) {
        for (;;) {
            std::size_t i;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                if (stop_ || next_ >= job_.chunks.size()) return;
                i = next_++;
                changed_.wait(lock, [&] { return stop_ || i < delivered_ + slots_.size(); });
                if (stop_) return;
            }
            Slot& s = slots_[i % slots_.size()];
            try {
                decode_chunk(job_, decoder, i, s.records);
            } catch (...) {
                s.error = std::current_exception();
            }
            {
                std::lock_guard<std::mutex> lock(mutex_);
                s.ready = true;
            }
            changed_.notify_all();
        }
    }

    const Job& job_;
    std::vector<Slot> slots_;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::size_t next_ = 0, delivered_ = 0;
    bool stop_ = false;
};

std::unique_ptr<laz::ChunkDecoder> make_decoder(const LaszipVlr& vlr, laz::Wanted wanted) {
    return vlr.layout.layered ? laz::make_layered_decoder(vlr.layout, wanted)
                              : laz::make_pointwise_decoder(vlr.layout, wanted);
}

void decode_chunks(const Job& job, const LaszipVlr& vlr, laz::Wanted wanted,
                   const Deliver& deliver) {
    const std::size_t threads = std::min<std::size_t>(
        static_cast<std::size_t>(std::max(1, thread_count())), job.chunks.size());
    if (threads <= 1) {
        auto decoder = make_decoder(vlr, wanted);
        std::vector<laz::Record> records;
        for (std::size_t i = 0; i < job.chunks.size(); ++i) {
            decode_chunk(job, *decoder, i, records);
            deliver(records.data(), records.size());
        }
        return;
    }
    std::vector<std::unique_ptr<laz::ChunkDecoder>> decoders;
    for (std::size_t t = 0; t < threads; ++t) decoders.push_back(make_decoder(vlr, wanted));
    Pipeline pipeline(job, decoders);
    pipeline.deliver_all(deliver);
}

}  // namespace

void read_laz_points(const std::string& path, const char* d, std::size_t size,
                     const LasHeader& header, const ReadOptions& options, LasPointBuilder& builder,
                     FileInfo& info) {
    const LaszipVlr vlr = parse_laszip_vlr(path, d, size, header);
    info.compression = vlr.describe();
    const std::vector<LazChunk> chunks = read_chunk_table(path, d, size, header, vlr);
    laz::Wanted wanted;
    wanted.intensity = options.keep_intensities;
    wanted.rgb = options.keep_colors && vlr.layout.rgb;
    RecordBlock block;
    block.stride = sizeof(laz::Record);
    block.rgb_offset = vlr.layout.rgb ? laz::kRecordRgbOffset : 0;
    const Job job{path, d, chunks};
    decode_chunks(job, vlr, wanted, [&](const laz::Record* records, std::size_t count) {
        block.data = reinterpret_cast<const char*>(records);
        block.count = count;
        builder.add(block);
    });
}

}  // namespace floorscan::io::detail
