#include "floorscan/depth/capture.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/readers.h"

#ifdef FLOORSCAN_HAVE_FREENECT
#include <libfreenect.h>
#endif

namespace floorscan::depth {

void CaptureOptions::validate() const {
    auto bad = [](const std::string& what) { throw UsageError("capture", "", "", what); };
    if (frames < 1 || frames > 100000) bad("frames must be 1 to 100000");
    if (!(rate_hz > 0 && rate_hz <= 60)) bad("the rate must be above 0 and at most 60 per second");
    if (!(distance_mm > 0)) bad("give the tape-measured distance in mm (--distance)");
    if (sensor.empty() || sensor.find('_') != std::string::npos) {
        bad("the sensor name must be non-empty and without '_' (it is a file-name token)");
    }
    if (out_dir.empty()) bad("give an output folder");
    if (timeout_s < 0) bad("the timeout must not be negative");
}

#ifdef FLOORSCAN_HAVE_FREENECT

bool capture_available() { return true; }

namespace {
struct CaptureState {
    const CaptureOptions* options;
    std::vector<std::string> files;
    std::chrono::steady_clock::time_point last_kept;
    bool any_kept = false;
    int width = 640, height = 480;
    std::string error;
};

void on_depth(freenect_device* dev, void* data, std::uint32_t) {
    auto* state = static_cast<CaptureState*>(freenect_get_user(dev));
    if (static_cast<int>(state->files.size()) >= state->options->frames || !state->error.empty()) {
        return;
    }
    auto now = std::chrono::steady_clock::now();
    double since = std::chrono::duration<double>(now - state->last_kept).count();
    if (state->any_kept && since < 1.0 / state->options->rate_hz) return;
    state->last_kept = now;
    state->any_kept = true;
    DepthFrame frame;
    frame.width = state->width;
    frame.height = state->height;
    frame.mm.resize(static_cast<std::size_t>(frame.width) * frame.height);
    // fakenect hands over its file buffer, which need not be 2-byte aligned: copy each sample.
    const auto* raw = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < frame.mm.size(); ++i) {
        std::uint16_t sample;
        std::memcpy(&sample, raw + 2 * i, sizeof sample);
        frame.mm[i] = kinect_disparity_to_mm(sample & 0x7FF);
    }
    std::ostringstream name;
    name << state->options->sensor << "_" << std::llround(state->options->distance_mm) << "_";
    name.width(2);
    name.fill('0');
    name << state->files.size() << ".csv";
    std::string path = state->options->out_dir + "/" + name.str();
    try {
        write_csv_frame(path, frame, 1);
        state->files.push_back(path);
    } catch (const Error& e) {
        state->error = e.what();  // never throw through libfreenect's C frames
    }
}
}  // namespace

std::vector<std::string> capture_kinect(const CaptureOptions& options) {
    options.validate();
    std::filesystem::create_directories(options.out_dir);
    freenect_context* ctx = nullptr;
    if (freenect_init(&ctx, nullptr) < 0 || !ctx) {
        throw InputError("capture", "", "", "libfreenect could not start (is libusb usable?)");
    }
    freenect_set_log_level(ctx, FREENECT_LOG_ERROR);
    freenect_select_subdevices(ctx, FREENECT_DEVICE_CAMERA);
    freenect_device* dev = nullptr;
    if (freenect_open_device(ctx, &dev, options.device_index) < 0 || !dev) {
        freenect_shutdown(ctx);
        throw InputError("capture", "", "",
                         "no Kinect v1 at index " + std::to_string(options.device_index));
    }
    CaptureState state;
    state.options = &options;
    freenect_frame_mode mode =
        freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT);
    state.width = mode.width;
    state.height = mode.height;
    freenect_set_user(dev, &state);
    freenect_set_depth_mode(dev, mode);
    freenect_set_depth_callback(dev, on_depth);
    if (freenect_start_depth(dev) < 0) {
        freenect_close_device(dev);
        freenect_shutdown(ctx);
        throw InputError("capture", "", "", "cannot start the depth stream");
    }
    double timeout =
        options.timeout_s > 0 ? options.timeout_s : options.frames / options.rate_hz + 10;
    auto start = std::chrono::steady_clock::now();
    log::info(log::str("capture: recording ", options.frames, " frames at ", options.rate_hz,
                       " per second at ", options.distance_mm, " mm"));
    bool stalled = false;
    while (static_cast<int>(state.files.size()) < options.frames && state.error.empty()) {
        timeval tv{0, 200000};
        if (freenect_process_events_timeout(ctx, &tv) < 0) {
            stalled = true;
            break;
        }
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            timeout) {
            stalled = true;
            break;
        }
    }
    freenect_stop_depth(dev);
    freenect_close_device(dev);
    freenect_shutdown(ctx);
    if (!state.error.empty()) throw OutputError("capture", "", "", state.error);
    if (stalled && static_cast<int>(state.files.size()) < options.frames) {
        throw InputError("capture", "", "",
                         "the depth stream stopped after " + std::to_string(state.files.size()) +
                             " of " + std::to_string(options.frames) + " frames");
    }
    return state.files;
}

#else

bool capture_available() { return false; }

std::vector<std::string> capture_kinect(const CaptureOptions& options) {
    options.validate();
    throw UsageError("capture", "", "",
                     "floorscan was built without libfreenect (libfreenect-dev)");
}

#endif

}  // namespace floorscan::depth
