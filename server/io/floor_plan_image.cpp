// Floor-plan images to occupancy grids (floor_plan_image.hpp). PNG through
// libpng's simplified API (errors come back as a message); Netpbm through
// libnetpbm reading an in-memory FILE, its errors caught with its jump buffer
// and its messages captured, so a bad file never ends the process.
#include "floor_plan_image.hpp"

#include "input_file.hpp"

#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

extern "C" {
#include <netpbm/pam.h>
}

namespace troupe {

namespace {

void check_size(long long width, long long height) {
    if (width <= 0 || height <= 0)
        throw ImageError("is empty (" + std::to_string(width) + " x " + std::to_string(height) + " px)");
    if (width > kMaxPlanSidePx || height > kMaxPlanSidePx || width * height > kMaxPlanPixels)
        throw ImageError("is " + std::to_string(width) + " x " + std::to_string(height) + " px; a floor plan has at most " +
                         std::to_string(kMaxPlanSidePx) + " px a side and " + std::to_string(kMaxPlanPixels >> 20) + " Mpx");
}

double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

OccupancyImage decode_png(const std::string& bytes, double threshold) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
        throw ImageError(std::string("is not a readable PNG: ") + image.message);
    struct Free { png_image* p; ~Free() { png_image_free(p); } } guard{&image};
    check_size(image.width, image.height);
    image.format = PNG_FORMAT_RGBA;
    std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr))
        throw ImageError(std::string("is not a readable PNG: ") + image.message);
    OccupancyImage out{static_cast<int>(image.width), static_cast<int>(image.height), {}};
    out.occupied.resize(static_cast<std::size_t>(out.width_px) * static_cast<std::size_t>(out.height_px));
    for (std::size_t i = 0; i < out.occupied.size(); ++i) {
        const std::uint8_t* p = &rgba[4 * i];
        const bool opaque = p[3] != 0;
        out.occupied[i] = opaque && luminance(p[0] / 255.0, p[1] / 255.0, p[2] / 255.0) < threshold ? 1 : 0;
    }
    return out;
}

// libnetpbm reports through pm_error: a message to this buffer, then a jump back to the reader.
thread_local std::string netpbm_message;
void keep_netpbm_message(const char* msg) {
    if (netpbm_message.empty()) netpbm_message = msg;
}
void drop_netpbm_note(const char*) {}

struct NetpbmRead {
    int width = 0, height = 0;
    bool too_big = false;
};

// C-style on purpose: nothing with a destructor lives between setjmp and a longjmp out of libnetpbm.
const char* read_netpbm(std::FILE* file, double threshold, std::vector<std::uint8_t>& occupied, NetpbmRead& info) {
    static jmp_buf jump;  // used under decode_netpbm's lock
    jmp_buf* previous = nullptr;
    struct pam pam;
    tuple* volatile row = nullptr;
    pm_setjmpbufsave(&jump, &previous);
    if (setjmp(jump) != 0) {
        if (row != nullptr) pnm_freepamrow(row);
        pm_setjmpbuf(previous);
        return "error";
    }
    // The struct's size up to tuple_type, as libnetpbm's PAM_STRUCT_SIZE gives it, but without
    // that macro's member access through a null pointer (undefined behaviour UBSan stops on).
    pnm_readpaminit(file, &pam, static_cast<int>(offsetof(struct pam, tuple_type) + sizeof pam.tuple_type));
    info.width = pam.width;
    info.height = pam.height;
    if (pam.width <= 0 || pam.height <= 0 || pam.width > kMaxPlanSidePx || pam.height > kMaxPlanSidePx ||
        static_cast<long long>(pam.width) * pam.height > kMaxPlanPixels) {
        info.too_big = true;
        pm_setjmpbuf(previous);
        return "size";
    }
    occupied.assign(static_cast<std::size_t>(pam.width) * static_cast<std::size_t>(pam.height), 0);
    row = pnm_allocpamrow(&pam);
    const double top = pam.maxval > 0 ? static_cast<double>(pam.maxval) : 1.0;
    // Channels: 1 grey (PBM, PGM) or 3 RGB (PPM); 2 and 4 would carry alpha.
    const unsigned depth = pam.depth;
    const bool alpha = depth == 2 || depth >= 4;
    for (int y = 0; y < pam.height; ++y) {
        pnm_readpamrow(&pam, row);
        for (int x = 0; x < pam.width; ++x) {
            const sample* s = row[x];
            const auto v = [&](unsigned k) { return static_cast<double>(s[k]) / top; };
            const double lum = depth >= 3 ? luminance(v(0), v(1), v(2)) : v(0);
            const bool opaque = !alpha || s[depth == 2 ? 1 : 3] != 0;
            occupied[static_cast<std::size_t>(y) * static_cast<std::size_t>(pam.width) + static_cast<std::size_t>(x)] =
                opaque && lum < threshold ? 1 : 0;
        }
    }
    pnm_freepamrow(row);
    pm_setjmpbuf(previous);
    return nullptr;
}

OccupancyImage decode_netpbm(const std::string& bytes, double threshold) {
    static std::mutex one_at_a_time;  // libnetpbm's jump buffer and message hook are the process's
    const std::lock_guard<std::mutex> lock(one_at_a_time);
    static const bool ready = [] {
        pm_init("troupe", 0);
        pm_setusererrormsgfn(keep_netpbm_message);
        pm_setusermessagefn(drop_netpbm_note);
        return true;
    }();
    (void)ready;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(fmemopen(const_cast<char*>(bytes.data()), bytes.size(), "rb"), std::fclose);
    if (!file) throw ImageError("cannot be read in memory");
    netpbm_message.clear();
    OccupancyImage out;
    NetpbmRead info;
    const char* failed = read_netpbm(file.get(), threshold, out.occupied, info);
    if (failed != nullptr && info.too_big) check_size(info.width, info.height);
    if (failed != nullptr) {
        std::string why = netpbm_message.empty() ? "a damaged or truncated file" : netpbm_message;
        while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
        throw ImageError("is not a readable PBM/PGM/PPM image: " + why);
    }
    out.width_px = info.width;
    out.height_px = info.height;
    return out;
}

}  // namespace

OccupancyImage decode_occupancy_image(const std::string& bytes, double threshold) {
    static const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.empty()) throw ImageError("is an empty file, not an image");
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) return decode_png(bytes, threshold);
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') return decode_netpbm(bytes, threshold);
    throw ImageError("is not an image troupe reads (PNG, or PBM/PGM/PPM)");
}

OccupancyImage read_occupancy_image(const std::string& path, double threshold) {
    std::string bytes;
    try {
        bytes = read_input_file(path, kMaxPlanFileBytes, "the floor-plan image");
    } catch (const InputFileError& e) {
        throw ImageError(e.what());
    }
    try {
        return decode_occupancy_image(bytes, threshold);
    } catch (const ImageError& e) {
        throw ImageError("the floor-plan image '" + path + "' " + e.what());
    }
}

}  // namespace troupe
