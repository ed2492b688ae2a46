#pragma once
// Procedural pictures for the textures: facades (windows, bricks, panels), roads with markings,
// zebra crossings, sidewalks, plazas, tunnels, and the sides of vehicles and people. All BGR, all
// tileable where they repeat, all drawn from a seeded Rng, rich in corners so that KLT tracking
// has something to hold on to.
#include <opencv2/core.hpp>

#include "sim/random.h"
#include "sim/traffic.h"

namespace canyon::sim {

/// Texel densities of the tiled pictures, texels per metre.
inline constexpr double kFacadeTexelsPerM = 64.0;   // 1024 x 1024 = 16 m x 16 m
inline constexpr double kPlazaTexelsPerM = 64.0;    // 512 = 8 m
inline constexpr double kSidewalkTexelsPerM = 64.0; // 512 along = 8 m; across: the sidewalk width
inline constexpr double kRoadTexelsPerM = 32.0;     // 512 along = 16 m; across: the road width
inline constexpr double kTerrainTexelsPerM = 32.0;  // 512 = 16 m
inline constexpr double kRoofTexelsPerM = 32.0;     // 256 = 8 m
inline constexpr double kTunnelTexelsPerM = 64.0;   // wall 512 x 256 = 8 m x 4 m, roof 256 = 4 m

cv::Mat paintFacade(int variant, Rng& rng);
cv::Mat paintRoof(Rng& rng);
cv::Mat paintPlaza(Rng& rng);
cv::Mat paintSidewalk(Rng& rng);                          ///< 512 x 128, kerb at row 0
cv::Mat paintTerrain(Rng& rng);
cv::Mat paintRoad(double road_half_m, bool lane1, Rng& rng); ///< 512 x 512, rows across the road
cv::Mat paintCrossing(double size_u_m, double size_v_m, Rng& rng);  ///< 512 x 512, zebras at the edges
cv::Mat paintTunnelWall(Rng& rng);
cv::Mat paintTunnelRoof(Rng& rng);

enum class ObjectFace { Side, Front, Back, Top };
/// Picture of one face of an object (the side with the front at the left), and its alpha
/// (empty when opaque).
void paintObject(ObjectClass cls, ObjectFace face, Rng& rng, cv::Mat& bgr, cv::Mat& alpha);

}  // namespace canyon::sim
