#include "sim/texture_paint.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace canyon::sim {
namespace {

cv::Scalar grey(double v) { return {v, v, v}; }
int px(double v) { return static_cast<int>(std::lround(v)); }
cv::Rect rect(double x0, double y0, double x1, double y1) { return {px(x0), px(y0), px(x1) - px(x0), px(y1) - px(y0)}; }

// Adds Gaussian grain (sigma grey levels).
void grain(cv::Mat& m, double sigma, Rng& rng) {
  cv::Mat n(m.size(), CV_16SC(m.channels())), m16;
  cv::RNG r(rng.next());
  r.fill(n, cv::RNG::NORMAL, 0.0, sigma);
  m.convertTo(m16, CV_16S);
  m16 += n;
  m16.convertTo(m, CV_8U);
}

// Tileable smooth noise in [-1, 1], `cells` random values across each side.
cv::Mat blotches(cv::Size size, int cells, Rng& rng) {
  cv::Mat small(cells, cells, CV_32F);
  for (int y = 0; y < cells; ++y)
    for (int x = 0; x < cells; ++x) small.at<float>(y, x) = static_cast<float>(rng.uniform(-1.0, 1.0));
  cv::Mat pad, big;
  cv::copyMakeBorder(small, pad, 2, 2, 2, 2, cv::BORDER_WRAP);
  const int sx = size.width / cells, sy = size.height / cells;
  cv::resize(pad, big, cv::Size((cells + 4) * sx, (cells + 4) * sy), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(2 * sx, 2 * sy, size.width, size.height)).clone();
}

// m *= 1 + amplitude * field.
void modulate(cv::Mat& m, const cv::Mat& field, double amplitude) {
  cv::Mat f = 1.0 + amplitude * field, mf;
  std::vector<cv::Mat> ch;
  cv::split(m, ch);
  for (auto& c : ch) {
    c.convertTo(mf, CV_32F);
    mf = mf.mul(f);
    mf.convertTo(c, CV_8U);
  }
  cv::merge(ch, m);
}

void weather(cv::Mat& m, Rng& rng, double dirt = 0.12, double sigma = 6.0) {
  modulate(m, blotches(m.size(), 8, rng), dirt);
  grain(m, sigma, rng);
}

// A window pane: frame, glass with a reflection gradient, sometimes blinds or a lit room.
void pane(cv::Mat& m, const cv::Rect& r, int frame, const cv::Scalar& frame_colour, Rng& rng) {
  cv::rectangle(m, r, frame_colour, cv::FILLED);
  const cv::Rect g(r.x + frame, r.y + frame, r.width - 2 * frame, r.height - 2 * frame);
  if (g.width <= 0 || g.height <= 0) return;
  const double base = rng.bernoulli(0.12) ? rng.uniform(170, 220) : rng.uniform(35, 110);
  for (int y = 0; y < g.height; ++y) {
    const double v = base + 40.0 * (1.0 - static_cast<double>(y) / g.height) * rng.uniform(0.6, 1.0);
    cv::line(m, {g.x, g.y + y}, {g.x + g.width - 1, g.y + y}, cv::Scalar(v * 1.08, v, v * 0.92));
  }
  if (rng.bernoulli(0.2))  // blinds
    for (int y = g.y; y < g.y + g.height / 2; y += 5) cv::line(m, {g.x, y}, {g.x + g.width - 1, y}, grey(190), 2);
  if (g.width > 40 && rng.bernoulli(0.5))  // mullion
    cv::rectangle(m, rect(g.x + g.width / 2.0 - frame / 2.0, g.y, g.x + g.width / 2.0 + frame / 2.0, g.y + g.height),
                  frame_colour, cv::FILLED);
}

cv::Mat facadeGlass(Rng& rng) {
  cv::Mat m(1024, 1024, CV_8UC3, cv::Scalar(140, 145, 150));
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 8; ++k) pane(m, cv::Rect(k * 128 + 4, f * 256 + 48, 120, 204), 5, grey(200), rng);
  for (int f = 0; f < 4; ++f) cv::line(m, {0, f * 256 + 44}, {1023, f * 256 + 44}, grey(90), 3);
  weather(m, rng, 0.08);
  return m;
}

cv::Mat facadeBrick(Rng& rng) {
  cv::Mat m(1024, 1024, CV_8UC3, cv::Scalar(150, 160, 170));  // mortar
  for (int row = 0; row < 1024 / 5; ++row) {
    const int off = (row % 2) * 8;
    for (int x = -off; x < 1024; x += 16) {
      const double v = rng.uniform(0.75, 1.15);
      cv::rectangle(m, cv::Rect(x + 1, row * 5 + 1, 15, 4), cv::Scalar(60 * v, 75 * v, 140 * v), cv::FILLED);
    }
  }
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < 5; ++k) {
      const double x0 = k * 204.8 + 60, y0 = f * 204.8 + 50;
      cv::rectangle(m, rect(x0 - 6, y0 - 10, x0 + 89, y0), grey(185), cv::FILLED);         // lintel
      pane(m, rect(x0, y0, x0 + 83, y0 + 109), 6, grey(235), rng);
      cv::line(m, {px(x0), px(y0 + 55)}, {px(x0 + 83), px(y0 + 55)}, grey(235), 4);      // transom
      cv::rectangle(m, rect(x0 - 8, y0 + 109, x0 + 91, y0 + 118), grey(200), cv::FILLED);  // sill
    }
  weather(m, rng, 0.1, 5.0);
  return m;
}

cv::Mat facadePanels(Rng& rng) {
  cv::Mat m(1024, 1024, CV_8UC3, cv::Scalar(165, 170, 172));
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 8; ++k) {
      const int x0 = k * 128 + 14, y0 = f * 256 + 70;
      pane(m, cv::Rect(x0, y0, 100, 115), 4, grey(70), rng);
    }
  for (int k = 0; k <= 4; ++k) {
    cv::line(m, {k * 256, 0}, {k * 256, 1023}, grey(95), 3);
    cv::line(m, {0, k * 256}, {1023, k * 256}, grey(95), 3);
  }
  weather(m, rng, 0.15, 7.0);
  return m;
}

cv::Mat facadeBalconies(Rng& rng) {
  cv::Mat m(1024, 1024, CV_8UC3, cv::Scalar(150, 190, 205));
  for (int f = 0; f < 5; ++f) {
    const double y0 = f * 204.8 + 40;
    for (int k = 0; k < 8; ++k) pane(m, rect(k * 128 + 20, y0, k * 128 + 84, y0 + 128), 5, grey(60), rng);
    // Balcony slab and railing.
    cv::rectangle(m, rect(0, y0 + 128, 1024, y0 + 142), grey(110), cv::FILLED);
    for (int x = 0; x < 1024; x += 8) cv::line(m, {x, px(y0 + 98)}, {x, px(y0 + 128)}, grey(40), 2);
    cv::line(m, {0, px(y0 + 98)}, {1023, px(y0 + 98)}, grey(40), 3);
  }
  weather(m, rng, 0.12, 6.0);
  return m;
}

cv::Mat asphalt(int w, int h, Rng& rng) {
  cv::Mat m(h, w, CV_8UC3, grey(rng.uniform(78, 92)));
  for (int k = 0; k < 6; ++k) {  // patches
    const int x = rng.uniformInt(0, w - 60), y = rng.uniformInt(0, h - 60);
    cv::rectangle(m, cv::Rect(x, y, rng.uniformInt(20, 60), rng.uniformInt(20, 60)), grey(rng.uniform(60, 100)), cv::FILLED);
  }
  for (int k = 0; k < 10; ++k) {  // cracks
    cv::Point p(rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1));
    for (int s = 0; s < 8; ++s) {
      const cv::Point q = p + cv::Point(rng.uniformInt(-12, 12), rng.uniformInt(-12, 12));
      cv::line(m, p, q, grey(45), 1);
      p = q;
    }
  }
  weather(m, rng, 0.2, 11.0);
  return m;
}

}  // namespace

cv::Mat paintFacade(int variant, Rng& rng) {
  switch (variant % 4) {
    case 0: return facadeGlass(rng);
    case 1: return facadeBrick(rng);
    case 2: return facadePanels(rng);
    default: return facadeBalconies(rng);
  }
}

cv::Mat paintRoof(Rng& rng) {
  cv::Mat m(256, 256, CV_8UC3, grey(125));
  for (int k = 0; k < 5; ++k)
    cv::rectangle(m, cv::Rect(rng.uniformInt(0, 220), rng.uniformInt(0, 220), 30, 30), grey(rng.uniform(60, 200)), cv::FILLED);
  weather(m, rng, 0.2, 8.0);
  return m;
}

cv::Mat paintPlaza(Rng& rng) {
  cv::Mat m(512, 512, CV_8UC3, grey(90));
  for (int y = 0; y < 512; y += 32)
    for (int x = 0; x < 512; x += 32) cv::rectangle(m, cv::Rect(x + 1, y + 1, 30, 30), grey(rng.uniform(135, 195)), cv::FILLED);
  weather(m, rng, 0.1, 6.0);
  return m;
}

cv::Mat paintSidewalk(Rng& rng) {
  cv::Mat m(128, 512, CV_8UC3, grey(100));
  for (int y = 12; y < 128; y += 32)
    for (int x = (y / 32 % 2) * 19; x < 512 + 38; x += 38)
      cv::rectangle(m, cv::Rect(x + 1, y + 1, 36, 30), grey(rng.uniform(150, 190)), cv::FILLED);
  cv::rectangle(m, cv::Rect(0, 0, 512, 10), grey(205), cv::FILLED);  // kerb stone
  for (int x = 0; x < 512; x += 64) cv::line(m, {x, 0}, {x, 9}, grey(120), 1);
  weather(m, rng, 0.1, 6.0);
  return m;
}

cv::Mat paintTerrain(Rng& rng) {
  cv::Mat m(512, 512, CV_8UC3, cv::Scalar(60, 115, 75));
  modulate(m, blotches(m.size(), 16, rng), 0.35);
  grain(m, 14.0, rng);
  return m;
}

cv::Mat paintRoad(double road_half, bool lane1, Rng& rng) {
  cv::Mat m = asphalt(512, 512, rng);
  const double rows_per_m = 512.0 / (2.0 * road_half);
  auto band = [&](double across_m, double width_m, const cv::Scalar& c, int x0, int x1) {
    const double y0 = across_m * rows_per_m, y1 = (across_m + width_m) * rows_per_m;
    cv::rectangle(m, rect(x0, y0, x1, std::max(y1, y0 + 1.0)), c, cv::FILLED);
  };
  const cv::Scalar white(215, 220, 220), yellow(60, 190, 215);
  band(0.3, 0.15, white, 0, 512);                        // edge lines
  band(2.0 * road_half - 0.45, 0.15, white, 0, 512);
  band(road_half - 0.22, 0.12, yellow, 0, 512);          // double centre line
  band(road_half + 0.10, 0.12, yellow, 0, 512);
  if (lane1)
    for (double side : {-1.0, 1.0})
      for (int x0 : {0, 256}) band(road_half + side * 3.5 - 0.06, 0.12, white, x0, x0 + 96);  // 3 m dash, 5 m gap
  grain(m, 4.0, rng);
  return m;
}

cv::Mat paintCrossing(double size_u, double size_v, Rng& rng) {
  cv::Mat m = asphalt(512, 512, rng);
  const double su = 512.0 / size_u, sv = 512.0 / size_v;
  const cv::Scalar white(210, 215, 215);
  // Bands 0.5..3.5 m inside each edge; 0.5 m stripes and gaps, clear of the corners.
  for (double v = 3.5; v + 0.5 <= size_v - 3.5; v += 1.0)
    for (double u0 : {0.5, size_u - 3.5}) cv::rectangle(m, rect(u0 * su, v * sv, (u0 + 3.0) * su, (v + 0.5) * sv), white, cv::FILLED);
  for (double u = 3.5; u + 0.5 <= size_u - 3.5; u += 1.0)
    for (double v0 : {0.5, size_v - 3.5}) cv::rectangle(m, rect(u * su, v0 * sv, (u + 0.5) * su, (v0 + 3.0) * sv), white, cv::FILLED);
  grain(m, 4.0, rng);
  return m;
}

cv::Mat paintTunnelWall(Rng& rng) {
  cv::Mat m(256, 512, CV_8UC3, grey(95));
  for (int y = 0; y < 224; y += 32)
    for (int x = 0; x < 512; x += 32) cv::rectangle(m, cv::Rect(x + 1, y + 1, 30, 30), grey(rng.uniform(160, 200)), cv::FILLED);
  cv::rectangle(m, cv::Rect(0, 224, 512, 32), grey(60), cv::FILLED);
  cv::rectangle(m, cv::Rect(200, 120, 40, 24), cv::Scalar(60, 160, 60), cv::FILLED);  // exit sign
  cv::rectangle(m, cv::Rect(208, 126, 24, 12), grey(240), cv::FILLED);
  weather(m, rng, 0.15, 6.0);
  return m;
}

cv::Mat paintTunnelRoof(Rng& rng) {
  cv::Mat m(256, 256, CV_8UC3, grey(70));
  cv::rectangle(m, cv::Rect(96, 0, 64, 256), grey(100), cv::FILLED);
  for (int y = 16; y < 256; y += 128) cv::rectangle(m, cv::Rect(112, y, 32, 80), grey(250), cv::FILLED);
  weather(m, rng, 0.15, 6.0);
  return m;
}

}  // namespace canyon::sim
