#include "render/Image.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Parallel.h"

#include <ImfArray.h>
#include <ImfRgbaFile.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <png.h>
#include <string>

namespace spindrift::render {

namespace fs = std::filesystem;

float ToneMap::encode(float v) const {
    v *= std::exp2(exposure);
    v = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
    if (gamma > 0.0f) {
        return std::pow(v, 1.0f / gamma);
    }
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

Image::Image(int width, int height, const Vec3f& fill)
    : width_(width), height_(height), pixels_(std::size_t(width) * height, fill) {
    if (width < 1 || height < 1) {
        throw Error("image: expected a positive size, found " + std::to_string(width) + "x" +
                    std::to_string(height));
    }
}

namespace {

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) {
            std::fclose(f);
        }
    }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors by longjmp; the message is kept so the Error can carry it.
void pngError(png_structp png, png_const_charp message) {
    auto* text = static_cast<std::string*>(png_get_error_ptr(png));
    *text = message;
    png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

}  // namespace

namespace {

/// What one libpng write needs. Everything is reached through one pointer so that no local
/// variable is live across setjmp (their values would be indeterminate after a longjmp).
struct PngWriteJob {
    std::FILE* out = nullptr;
    png_uint_32 width = 0;
    png_uint_32 height = 0;
    bool alpha = false;
    bool srgb = false;
    std::vector<png_bytep> rows;
    std::string message;
};

bool writePngRows(PngWriteJob* job) {
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &job->message, pngError, pngWarning);
    if (!png) {
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(png)) != 0) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, job->out);
    png_set_IHDR(png, info, job->width, job->height, 8,
                 job->alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // A fast zlib level: a 1280x720 frame compresses in milliseconds rather than ~100 ms.
    png_set_compression_level(png, 3);
    if (job->srgb) {
        png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    }
    png_write_info(png, info);
    png_write_image(png, job->rows.data());
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

void Image::writePng(const fs::path& file, const ToneMap& toneMap, bool withAlpha) const {
    const bool alpha = withAlpha && hasAlpha();
    const int channels = alpha ? 4 : 3;
    std::vector<png_byte> data(std::size_t(width_) * height_ * channels);
    // Rows in parallel: the tone curve's power per channel is most of the write stage.
    parallelFor(0, height_, [&](std::int64_t y) {
        const std::size_t end = std::size_t(y + 1) * width_;
        for (std::size_t i = std::size_t(y) * width_; i < end; ++i) {
            for (int c = 0; c < 3; ++c) {
                data[i * channels + c] =
                    png_byte(std::lround(255.0f * toneMap.encode(pixels_[i][c])));
            }
            if (alpha) {
                data[i * channels + 3] =
                    png_byte(std::lround(255.0f * std::clamp(alpha_[i], 0.0f, 1.0f)));
            }
        }
    });
    auto job = std::make_unique<PngWriteJob>();
    job->width = png_uint_32(width_);
    job->height = png_uint_32(height_);
    job->alpha = alpha;
    job->srgb = toneMap.gamma <= 0.0f;
    job->rows.resize(height_);
    for (int y = 0; y < height_; ++y) {
        job->rows[y] = data.data() + std::size_t(y) * width_ * channels;
    }

    AtomicFile atomic(file, AtomicFile::Folder::create);
    FilePtr out(std::fopen(atomic.path().c_str(), "wb"));
    if (!out) {
        throw Error(file.string() + ": cannot write PNG: " + std::strerror(errno));
    }
    job->out = out.get();
    const bool ok = writePngRows(job.get());
    const bool flushed = std::fflush(out.get()) == 0;
    out.reset();
    if (!ok || !flushed) {
        throw Error(file.string() +
                    ": cannot write PNG: " + (job->message.empty() ? "I/O error" : job->message));
    }
    atomic.commit();
}

namespace {

/// As PngWriteJob, for reading.
struct PngReadJob {
    std::FILE* in = nullptr;
    std::string message;
    png_uint_32 width = 0;
    png_uint_32 height = 0;
    int channels = 0;
    std::vector<png_byte> data;
    std::vector<png_bytep> rows;
};

bool readPngRows(PngReadJob* job) {
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, &job->message, pngError, pngWarning);
    if (!png) {
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(png)) != 0) {
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    png_init_io(png, job->in);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    job->width = png_get_image_width(png, info);
    job->height = png_get_image_height(png, info);
    png_set_strip_16(png);
    png_set_packing(png);
    png_set_expand(png);
    png_set_gray_to_rgb(png);
    png_read_update_info(png, info);
    job->channels = png_get_channels(png, info);
    job->data.resize(std::size_t(job->width) * job->height * job->channels);
    job->rows.resize(job->height);
    for (png_uint_32 y = 0; y < job->height; ++y) {
        job->rows[y] = job->data.data() + std::size_t(y) * job->width * job->channels;
    }
    png_read_image(png, job->rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

}  // namespace

Image Image::readPng(const fs::path& file) {
    FilePtr in(std::fopen(file.c_str(), "rb"));
    if (!in) {
        throw Error(file.string() + ": cannot open PNG: " + std::strerror(errno));
    }
    png_byte signature[8] = {};
    if (std::fread(signature, 1, 8, in.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
        throw Error(file.string() + ": not a PNG file (bad signature)");
    }
    auto state = std::make_unique<PngReadJob>();
    state->in = in.get();
    if (!readPngRows(state.get())) {
        throw Error(file.string() + ": cannot read PNG: " +
                    (state->message.empty() ? "out of memory" : state->message));
    }
    const int channels = state->channels;
    const std::vector<png_byte>& data = state->data;

    Image image(int(state->width), int(state->height));
    if (channels == 4) {
        image.alpha_.resize(image.pixels_.size());
    }
    for (std::size_t i = 0; i < image.pixels_.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            image.pixels_[i][c] = float(data[i * channels + c]) / 255.0f;
        }
        if (channels == 4) {
            image.alpha_[i] = float(data[i * channels + 3]) / 255.0f;
        }
    }
    return image;
}

void Image::writeExr(const fs::path& file, float exposure) const {
    const float scale = std::exp2(exposure);
    std::vector<Imf::Rgba> data(pixels_.size());
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const Vec3f v = pixels_[i] * scale;
        data[i] =
            Imf::Rgba(half(v.x()), half(v.y()), half(v.z()), half(hasAlpha() ? alpha_[i] : 1.0f));
    }
    AtomicFile atomic(file, AtomicFile::Folder::create);
    try {
        Imf::RgbaOutputFile out(atomic.path().c_str(), width_, height_, Imf::WRITE_RGBA, 1.0f,
                                Imath::V2f(0.0f, 0.0f), 1.0f, Imf::INCREASING_Y,
                                Imf::ZIP_COMPRESSION);
        out.setFrameBuffer(data.data(), 1, std::size_t(width_));
        out.writePixels(height_);
    } catch (const std::exception& e) {
        throw Error(file.string() + ": cannot write EXR: " + e.what());
    }
    atomic.commit();
}

Image Image::readExr(const fs::path& file) {
    try {
        Imf::RgbaInputFile in(file.c_str());
        const Imath::Box2i window = in.dataWindow();
        const int width = window.max.x - window.min.x + 1;
        const int height = window.max.y - window.min.y + 1;
        Imf::Array2D<Imf::Rgba> data(height, width);
        // The frame buffer is addressed by absolute pixel coordinates of the data window.
        in.setFrameBuffer(&data[0][0] - window.min.x - std::ptrdiff_t(window.min.y) * width, 1,
                          std::size_t(width));
        in.readPixels(window.min.y, window.max.y);
        Image image(width, height);
        image.alpha_.resize(image.pixels_.size());
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const Imf::Rgba& p = data[y][x];
                const std::size_t i = std::size_t(y) * width + x;
                image.pixels_[i] = Vec3f(float(p.r), float(p.g), float(p.b));
                image.alpha_[i] = float(p.a);
            }
        }
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(file.string() + ": cannot read EXR: " + e.what());
    }
}

}  // namespace spindrift::render
