#include "sim/rasterizer.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace canyon::sim {
namespace {

struct Level {
  const uint8_t* data;
  const uint8_t* alpha;
  std::size_t step, astep;
  int mask_w, mask_h;
  double scale;  // 2^-level
};

inline int floorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}

// floor(log2(x)) for x > 0 from the exponent bits.
inline int ilog2(double x) { return static_cast<int>((std::bit_cast<uint64_t>(x) >> 52) & 0x7ff) - 1023; }

template <int C, bool Alpha>
void fill(const RasterFace& f, Canvas& cv) {
  const Texture& tex = *f.tex;
  std::array<Level, 16> lv{};
  const int nl = std::min(tex.levels(), 16);
  for (int l = 0; l < nl; ++l) {
    const cv::Mat& m = tex.level(l);
    lv[static_cast<std::size_t>(l)] = {m.ptr<uint8_t>(), Alpha ? tex.alpha(l).ptr<uint8_t>() : nullptr, m.step[0],
                                       Alpha ? tex.alpha(l).step[0] : 0, m.cols - 1, m.rows - 1, std::ldexp(1.0, -l)};
  }
  const double m00 = f.M(0, 0), m01 = f.M(0, 1), m02 = f.M(0, 2), m10 = f.M(1, 0), m11 = f.M(1, 1), m12 = f.M(1, 2);
  const double m20 = f.M(2, 0), m21 = f.M(2, 1), m22 = f.M(2, 2);
  const int W = cv.image.cols, H = cv.image.rows;
  double vmin = 1e300, vmax = -1e300;
  for (int k = 0; k < f.n; ++k)
    vmin = std::min(vmin, f.poly[static_cast<std::size_t>(k)].y()), vmax = std::max(vmax, f.poly[static_cast<std::size_t>(k)].y());
  const int y0 = std::max(0, static_cast<int>(std::ceil(vmin))), y1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)) - 1);
  // Brightness in 8.8 fixed point.
  const int g0 = static_cast<int>(f.gain[0] * 256.0f + 0.5f), g1 = static_cast<int>(f.gain[1] * 256.0f + 0.5f),
            g2 = static_cast<int>(f.gain[2] * 256.0f + 0.5f);
  for (int y = y0; y <= y1; ++y) {
    double xl = 1e300, xr = -1e300;
    const double yc = y;
    for (int k = 0; k < f.n; ++k) {
      const Eigen::Vector2d& p = f.poly[static_cast<std::size_t>(k)];
      const Eigen::Vector2d& q = f.poly[static_cast<std::size_t>((k + 1) % f.n)];
      if ((p.y() <= yc && yc < q.y()) || (q.y() <= yc && yc < p.y())) {
        const double x = p.x() + (yc - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
        xl = std::min(xl, x), xr = std::max(xr, x);
      }
    }
    if (xl > xr) continue;
    // Only the columns the distortion warp reads.
    const int lo = cv.row_lo.empty() ? 0 : cv.row_lo[static_cast<std::size_t>(y)];
    const int hi = cv.row_hi.empty() ? W - 1 : cv.row_hi[static_cast<std::size_t>(y)];
    const int xa = std::max(lo, static_cast<int>(std::ceil(xl))), xb = std::min(hi, static_cast<int>(std::ceil(xr)) - 1);
    if (xa > xb) continue;
    uint8_t* img = cv.image.ptr<uint8_t>(y);
    float* zb = cv.inv_depth.ptr<float>(y);
    uint16_t* lb = cv.label.ptr<uint16_t>(y);
    double S = m00 * xa + m01 * yc + m02, T = m10 * xa + m11 * yc + m12, Wd = m20 * xa + m21 * yc + m22;
    const Level* L = &lv[0];
    int next_lod = xa;  // the mip level changes slowly along a row: choose it every 8 pixels
    for (int x = xa; x <= xb; ++x, S += m00, T += m10, Wd += m20) {
      const auto w = static_cast<float>(Wd);
      if (!(w > zb[x])) continue;
      const double z = 1.0 / Wd;
      const double s = std::clamp(S * z, -1e8, 1e8), t = std::clamp(T * z, -1e8, 1e8);
      if (x >= next_lod) {
        // Texel footprint of the pixel: |d(s, t) / d(u, v)|.
        const double sdu = z * (m00 - s * m20), tdu = z * (m10 - t * m20);
        const double sdv = z * (m01 - s * m21), tdv = z * (m11 - t * m21);
        const double rho2 = std::max(sdu * sdu + tdu * tdu, sdv * sdv + tdv * tdv);
        // Level round(log2 rho + 0.5): a footprint of one to two texels per pixel, so that
        // edges in the texture are never thinner than a pixel (no aliasing of corners).
        L = &lv[static_cast<std::size_t>(rho2 > 0.25 ? std::min(nl - 1, ilog2(4.0 * rho2) >> 1) : 0)];
        next_lod = x + 8;
      }
      const double sl = s * L->scale - 0.5, tl = t * L->scale - 0.5;
      const int i0 = floorInt(sl), j0 = floorInt(tl);
      const int fs = static_cast<int>((sl - i0) * 256.0), ft = static_cast<int>((tl - j0) * 256.0);
      const int ia = i0 & L->mask_w, ib = (i0 + 1) & L->mask_w;
      const int ja = j0 & L->mask_h, jb = (j0 + 1) & L->mask_h;
      if constexpr (Alpha) {
        const uint8_t* a0 = L->alpha + static_cast<std::size_t>(ja) * L->astep;
        const uint8_t* a1 = L->alpha + static_cast<std::size_t>(jb) * L->astep;
        const int top = a0[ia] * (256 - fs) + a0[ib] * fs, bot = a1[ia] * (256 - fs) + a1[ib] * fs;
        if (top * (256 - ft) + bot * ft < (128 << 16)) continue;
      }
      const uint8_t* r0 = L->data + static_cast<std::size_t>(ja) * L->step;
      const uint8_t* r1 = L->data + static_cast<std::size_t>(jb) * L->step;
      uint8_t* out = img + C * x;
      for (int c = 0; c < C; ++c) {
        const int top = r0[C * ia + c] * (256 - fs) + r0[C * ib + c] * fs;
        const int bot = r1[C * ia + c] * (256 - fs) + r1[C * ib + c] * fs;
        const int v = (top * (256 - ft) + bot * ft) >> 16;  // 0..255
        const int g = c == 0 ? g0 : (c == 1 ? g1 : g2);
        out[c] = static_cast<uint8_t>(std::min(255, (v * g + 128) >> 8));
      }
      zb[x] = w;
      lb[x] = f.label;
    }
  }
}

}  // namespace

void rasterize(const RasterFace& f, Canvas& canvas) {
  if (f.n < 3 || !f.tex) return;
  const bool alpha = f.tex->hasAlpha();
  if (canvas.image.channels() == 1)
    alpha ? fill<1, true>(f, canvas) : fill<1, false>(f, canvas);
  else
    alpha ? fill<3, true>(f, canvas) : fill<3, false>(f, canvas);
}

}  // namespace canyon::sim
