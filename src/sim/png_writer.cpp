#include "sim/png_writer.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <zlib.h>

#include "common/diagnostics.h"

namespace canyon::sim {
namespace {

void put32(std::vector<unsigned char>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

// length, type, data, CRC-32 of type and data (PNG spec, section 5.3)
void chunk(std::vector<unsigned char>& out, const char* type, const unsigned char* data, std::size_t n) {
  put32(out, static_cast<uint32_t>(n));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  if (n) out.insert(out.end(), data, data + n);
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(n + 4));
  put32(out, static_cast<uint32_t>(crc));
}

}  // namespace

std::vector<unsigned char> encodePng(const cv::Mat& img, int zlib_level) {
  const int type = img.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_16UC1)
    throw std::invalid_argument("png: only 8-bit grey, 8-bit BGR and 16-bit grey images");
  const int w = img.cols, h = img.rows;
  const bool wide = type == CV_16UC1, colour = type == CV_8UC3;
  const std::size_t bpp = wide ? 2 : (colour ? 3 : 1);  // bytes per pixel
  const std::size_t row_bytes = bpp * static_cast<std::size_t>(w);

  // Filtered scan lines: a filter byte, then the row. Sub (1) for pictures, Up (2) for labels.
  std::vector<unsigned char> raw((row_bytes + 1) * static_cast<std::size_t>(h));
  std::vector<unsigned char> cur(row_bytes), prev(row_bytes, 0);
  for (int y = 0; y < h; ++y) {
    const unsigned char* src = img.ptr<unsigned char>(y);
    if (wide) {  // big-endian samples
      const uint16_t* s16 = img.ptr<uint16_t>(y);
      for (std::size_t x = 0; x < static_cast<std::size_t>(w); ++x) {
        cur[2 * x] = static_cast<unsigned char>(s16[x] >> 8);
        cur[2 * x + 1] = static_cast<unsigned char>(s16[x] & 0xff);
      }
    } else if (colour) {  // BGR -> RGB
      for (std::size_t x = 0; x < static_cast<std::size_t>(w); ++x)
        cur[3 * x] = src[3 * x + 2], cur[3 * x + 1] = src[3 * x + 1], cur[3 * x + 2] = src[3 * x];
    } else {
      std::memcpy(cur.data(), src, row_bytes);
    }
    unsigned char* out = raw.data() + static_cast<std::size_t>(y) * (row_bytes + 1);
    if (wide) {
      out[0] = 2;
      for (std::size_t i = 0; i < row_bytes; ++i) out[1 + i] = static_cast<unsigned char>(cur[i] - prev[i]);
    } else {
      out[0] = 1;
      for (std::size_t i = 0; i < row_bytes; ++i)
        out[1 + i] = static_cast<unsigned char>(cur[i] - (i >= bpp ? cur[i - bpp] : 0));
    }
    std::swap(cur, prev);
  }

  // Sensor noise leaves LZ77 little to find in pictures: Huffman coding alone is twice as fast
  // and as small. Label rows are long runs: RLE.
  z_stream zs{};
  if (deflateInit2(&zs, zlib_level, Z_DEFLATED, 15, 8, wide ? Z_RLE : Z_HUFFMAN_ONLY) != Z_OK)
    throw std::runtime_error("png: zlib initialisation failed");
  std::vector<unsigned char> z(deflateBound(&zs, static_cast<uLong>(raw.size())));
  zs.next_in = raw.data();
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = z.data();
  zs.avail_out = static_cast<uInt>(z.size());
  const int rc = deflate(&zs, Z_FINISH);
  const std::size_t z_len = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("png: zlib compression failed");

  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<uint32_t>(w));
  put32(ihdr, static_cast<uint32_t>(h));
  ihdr.push_back(wide ? 16 : 8);       // bit depth
  ihdr.push_back(colour ? 2 : 0);      // colour type: truecolour or greyscale
  ihdr.insert(ihdr.end(), {0, 0, 0});  // deflate, adaptive filtering, no interlace
  chunk(png, "IHDR", ihdr.data(), ihdr.size());
  chunk(png, "IDAT", z.data(), z_len);
  chunk(png, "IEND", nullptr, 0);
  return png;
}

void writePngFile(const std::string& path, const cv::Mat& image, int zlib_level) {
  const std::vector<unsigned char> bytes = encodePng(image, zlib_level);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw InputError(path, 0, "cannot write the image");
}

}  // namespace canyon::sim
