// Pictures of the faces of vehicles and people (texture_paint.h). Side pictures show the front at
// the left; the renderer mirrors them for the right-hand side. Body colours are mid grey and get
// tinted per object.
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "sim/texture_paint.h"

namespace canyon::sim {
namespace {

cv::Scalar grey(double v) { return {v, v, v}; }
int px(double v) { return static_cast<int>(std::lround(v)); }

void wheel(cv::Mat& m, cv::Mat* alpha, cv::Point c, int r) {
  cv::circle(m, c, r, grey(25), cv::FILLED);
  cv::circle(m, c, r / 2, grey(150), cv::FILLED);
  cv::circle(m, c, r / 5, grey(60), cv::FILLED);
  if (alpha) cv::circle(*alpha, c, r, cv::Scalar(255), cv::FILLED);
}

void glass(cv::Mat& m, const cv::Rect& r, Rng& rng) {
  const double v = rng.uniform(30, 70);
  for (int y = 0; y < r.height; ++y)
    cv::line(m, {r.x, r.y + y}, {r.x + r.width - 1, r.y + y}, grey(v + 50.0 * (1.0 - static_cast<double>(y) / r.height)));
}

void grainy(cv::Mat& m, Rng& rng) {
  cv::Mat n(m.size(), CV_16SC3), m16;
  cv::RNG r(rng.next());
  r.fill(n, cv::RNG::NORMAL, 0.0, 5.0);
  m.convertTo(m16, CV_16S);
  m16 += n;
  m16.convertTo(m, CV_8U);
}

void carFace(ObjectFace face, Rng& rng, cv::Mat& m) {
  const cv::Scalar body = grey(160);
  switch (face) {
    case ObjectFace::Side: {  // 256 x 128 = 4.4 m x 1.5 m, front at the left
      m = cv::Mat(128, 256, CV_8UC3, grey(0));
      cv::rectangle(m, cv::Rect(0, 50, 256, 62), body, cv::FILLED);
      cv::fillConvexPoly(m, std::vector<cv::Point>{{50, 50}, {80, 8}, {200, 8}, {232, 50}}, body);
      glass(m, cv::Rect(84, 14, 52, 34), rng);
      glass(m, cv::Rect(142, 14, 54, 34), rng);
      cv::line(m, {139, 10}, {139, 112}, grey(70), 2);  // door gap
      cv::line(m, {60, 52}, {60, 110}, grey(90), 1);
      cv::rectangle(m, cv::Rect(118, 62, 12, 4), grey(220), cv::FILLED);  // handles
      cv::rectangle(m, cv::Rect(178, 62, 12, 4), grey(220), cv::FILLED);
      cv::rectangle(m, cv::Rect(0, 98, 256, 4), grey(90), cv::FILLED);
      wheel(m, nullptr, {48, 104}, 24);
      wheel(m, nullptr, {206, 104}, 24);
      break;
    }
    case ObjectFace::Front:
    case ObjectFace::Back: {  // 128 x 128 = 1.8 m x 1.5 m
      m = cv::Mat(128, 128, CV_8UC3, grey(0));
      cv::rectangle(m, cv::Rect(0, 45, 128, 70), body, cv::FILLED);
      cv::fillConvexPoly(m, std::vector<cv::Point>{{10, 45}, {22, 6}, {106, 6}, {118, 45}}, body);
      glass(m, cv::Rect(24, 10, 80, 33), rng);
      const cv::Scalar lamp = face == ObjectFace::Front ? grey(240) : cv::Scalar(40, 40, 210);
      cv::rectangle(m, cv::Rect(6, 58, 24, 12), lamp, cv::FILLED);
      cv::rectangle(m, cv::Rect(98, 58, 24, 12), lamp, cv::FILLED);
      if (face == ObjectFace::Front)
        for (int x = 38; x < 90; x += 6) cv::line(m, {x, 60}, {x, 76}, grey(40), 2);  // grille
      cv::rectangle(m, cv::Rect(44, 84, 40, 12), grey(235), cv::FILLED);  // plate
      cv::rectangle(m, cv::Rect(0, 100, 128, 12), grey(60), cv::FILLED);   // bumper
      cv::rectangle(m, cv::Rect(6, 112, 20, 16), grey(25), cv::FILLED);    // tyres
      cv::rectangle(m, cv::Rect(102, 112, 20, 16), grey(25), cv::FILLED);
      break;
    }
    case ObjectFace::Top: {  // 256 x 128: length along columns
      m = cv::Mat(128, 256, CV_8UC3, body);
      glass(m, cv::Rect(60, 8, 30, 112), rng);
      glass(m, cv::Rect(190, 12, 20, 104), rng);
      break;
    }
  }
}

void busFace(ObjectClass cls, ObjectFace face, Rng& rng, cv::Mat& m) {
  const bool bus = cls == ObjectClass::Bus;
  const cv::Scalar body = grey(bus ? 175 : 150);
  if (face == ObjectFace::Side) {  // 512 x 128
    m = cv::Mat(128, 512, CV_8UC3, body);
    if (bus) {
      for (int x = 20; x < 480; x += 58) glass(m, cv::Rect(x, 18, 52, 44), rng);
      cv::rectangle(m, cv::Rect(40, 18, 40, 96), grey(60), cv::FILLED);  // door
      cv::rectangle(m, cv::Rect(0, 70, 512, 10), grey(90), cv::FILLED);
    } else {
      cv::rectangle(m, cv::Rect(0, 20, 120, 108), grey(120), cv::FILLED);  // cab
      glass(m, cv::Rect(14, 26, 70, 40), rng);
      cv::rectangle(m, cv::Rect(128, 0, 384, 112), grey(225), cv::FILLED);  // cargo box
      for (int x = 140; x < 500; x += 90) cv::rectangle(m, cv::Rect(x, 30, 50, 40), grey(rng.uniform(40, 120)), cv::FILLED);
      cv::line(m, {128, 0}, {128, 112}, grey(60), 3);
    }
    for (int x : bus ? std::vector<int>{90, 420} : std::vector<int>{70, 340, 420}) wheel(m, nullptr, {x, 112}, 18);
  } else if (face == ObjectFace::Top) {
    m = cv::Mat(128, 512, CV_8UC3, grey(bus ? 140 : 200));
    for (int x = 60; x < 480; x += 110) cv::rectangle(m, cv::Rect(x, 30, 60, 68), grey(110), cv::FILLED);
  } else {  // 128 x 128 front/back
    m = cv::Mat(128, 128, CV_8UC3, body);
    glass(m, cv::Rect(10, 12, 108, face == ObjectFace::Front ? 60 : 36), rng);
    if (bus && face == ObjectFace::Front) cv::rectangle(m, cv::Rect(20, 2, 88, 9), cv::Scalar(20, 160, 230), cv::FILLED);
    const cv::Scalar lamp = face == ObjectFace::Front ? grey(240) : cv::Scalar(40, 40, 210);
    cv::rectangle(m, cv::Rect(6, 96, 18, 10), lamp, cv::FILLED);
    cv::rectangle(m, cv::Rect(104, 96, 18, 10), lamp, cv::FILLED);
    cv::rectangle(m, cv::Rect(0, 112, 128, 16), grey(50), cv::FILLED);
  }
}

// A standing person seen from the front/back (64 x 128 = 0.5 m x 1.75 m) or the side.
void person(ObjectFace face, Rng& rng, cv::Mat& m, cv::Mat& a, bool riding = false) {
  m = cv::Mat(128, 64, CV_8UC3, grey(0));
  a = cv::Mat(128, 64, CV_8UC1, cv::Scalar(0));
  const cv::Scalar skin = cv::Scalar(120, 150, 190) * rng.uniform(0.6, 1.1), shirt = grey(rng.uniform(90, 230));
  const cv::Scalar pants = grey(rng.uniform(30, 90)), hair = grey(rng.uniform(20, 60));
  const bool side = face == ObjectFace::Side;
  const int cx = 32, half = side ? 11 : 15;
  auto both = [&](auto draw, const cv::Scalar& c) {
    draw(m, c);
    draw(a, cv::Scalar(255));
  };
  both([&](cv::Mat& t, const cv::Scalar& c) { cv::circle(t, {cx, 10}, 9, c, cv::FILLED); }, skin);
  cv::ellipse(m, {cx, 8}, {9, 7}, 0, 180, 360, hair, cv::FILLED);
  if (face == ObjectFace::Back) cv::circle(m, {cx, 10}, 9, hair, cv::FILLED);
  both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx - half, 20, 2 * half, 46), c, cv::FILLED); }, shirt);
  if (!side) {  // arms
    both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx - half - 7, 22, 6, 40), c, cv::FILLED); }, shirt);
    both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx + half + 1, 22, 6, 40), c, cv::FILLED); }, shirt);
  }
  if (riding) return;
  if (side) {  // legs in mid-stride
    for (int dx : {-14, 14})
      both([&](cv::Mat& t, const cv::Scalar& c) { cv::line(t, {cx, 68}, {cx + dx, 122}, c, 7); }, pants);
    both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx - half + 2, 20, 2 * half - 4, 50), c, cv::FILLED); }, shirt);
    for (int dx : {-14, 14})
      both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx + dx - 5, 121, 10, 6), c, cv::FILLED); }, grey(20));
    return;
  }
  const int leg = 6;
  both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx - half + 1, 66, 2 * leg - 2, 60), c, cv::FILLED); }, pants);
  both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx + half - 2 * leg + 1, 66, 2 * leg - 2, 60), c, cv::FILLED); }, pants);
  both([&](cv::Mat& t, const cv::Scalar& c) { cv::rectangle(t, cv::Rect(cx - half, 122, 2 * half, 6), c, cv::FILLED); }, grey(20));
}

void bicycle(ObjectFace face, Rng& rng, cv::Mat& m, cv::Mat& a) {
  if (face != ObjectFace::Side) {  // rider from the front or back on a thin wheel
    person(face, rng, m, a, true);
    cv::rectangle(m, cv::Rect(28, 66, 8, 62), grey(30), cv::FILLED);
    cv::rectangle(a, cv::Rect(28, 66, 8, 62), cv::Scalar(255), cv::FILLED);
    return;
  }
  m = cv::Mat(128, 128, CV_8UC3, grey(0));  // 1.8 m x 1.7 m, front at the left
  a = cv::Mat(128, 128, CV_8UC1, cv::Scalar(0));
  const int r = px(0.34 / 1.7 * 128);
  for (cv::Point c : {cv::Point(22, 127 - r), cv::Point(106, 127 - r)}) {
    cv::circle(m, c, r, grey(30), 3);
    cv::circle(a, c, r, cv::Scalar(255), 3);
    cv::line(m, c - cv::Point(r, 0), c + cv::Point(r, 0), grey(150), 1);
    cv::line(a, c - cv::Point(r, 0), c + cv::Point(r, 0), cv::Scalar(255), 1);
  }
  const std::vector<cv::Point> frame = {{22, 127 - r}, {50, 80}, {90, 80}, {106, 127 - r}, {64, 127 - r}, {50, 80}};
  cv::polylines(m, frame, false, cv::Scalar(40, 40, 180), 3);
  cv::polylines(a, frame, false, cv::Scalar(255), 3);
  cv::Mat pm, pa;
  person(ObjectFace::Side, rng, pm, pa, true);  // rider: upper body over the saddle
  const cv::Rect dst(54, 8, 64, 70);
  pm(cv::Rect(0, 0, 64, 70)).copyTo(m(dst), pa(cv::Rect(0, 0, 64, 70)));
  cv::bitwise_or(a(dst), pa(cv::Rect(0, 0, 64, 70)), a(dst));
  cv::line(m, {70, 70}, {64, 127 - r}, grey(50), 5);  // leg to the pedal
  cv::line(a, {70, 70}, {64, 127 - r}, cv::Scalar(255), 5);
}

}  // namespace

void paintObject(ObjectClass cls, ObjectFace face, Rng& rng, cv::Mat& bgr, cv::Mat& alpha) {
  alpha.release();
  switch (cls) {
    case ObjectClass::Car:
      carFace(face, rng, bgr);
      if (face != ObjectFace::Top) {  // the cabin is narrower than the body: cut out the rest
        cv::cvtColor(bgr, alpha, cv::COLOR_BGR2GRAY);
        cv::threshold(alpha, alpha, 0, 255, cv::THRESH_BINARY);
      }
      break;
    case ObjectClass::Bus:
    case ObjectClass::Truck: busFace(cls, face, rng, bgr); break;
    case ObjectClass::Person:
      if (face == ObjectFace::Top) {
        bgr = cv::Mat(64, 64, CV_8UC3, grey(rng.uniform(20, 70)));
        alpha = cv::Mat(64, 64, CV_8UC1, cv::Scalar(255));
      } else {
        person(face, rng, bgr, alpha);
      }
      break;
    case ObjectClass::Bicycle:
      if (face == ObjectFace::Top) {
        bgr = cv::Mat(64, 128, CV_8UC3, grey(80));
      } else {
        bicycle(face, rng, bgr, alpha);
      }
      break;
  }
  grainy(bgr, rng);
}

}  // namespace canyon::sim
