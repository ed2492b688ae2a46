#pragma once
// Broadcast ionosphere and a priori troposphere models.
#include "common/geodesy.h"
#include "common/time.h"
#include "gnss/ephemeris.h"

namespace canyon::gnss {

/// Klobuchar L1 ionospheric delay in metres (IS-GPS-200 20.3.3.5.2.5). Works for BeiDou B1I
/// coefficients too (the same formula, scaled by the caller to the signal: (f_L1/f)^2).
double klobucharDelay(const Klobuchar& k, GpsTime t, const Geodetic& rx, const AzEl& azel);

/// Saastamoinen zenith delays with standard atmosphere (humidity 0.7 by default), mapped to
/// the elevation with the Niell mapping function (dry and wet). Returns slant delay, m.
double tropoDelay(GpsTime t, const Geodetic& rx, const AzEl& azel, double humidity = 0.7);

/// Niell (1996) dry and wet mapping functions.
void niellMapping(GpsTime t, const Geodetic& rx, double el, double& m_dry, double& m_wet);

/// Saastamoinen zenith hydrostatic and wet delays, m.
void saastamoinenZenith(const Geodetic& rx, double humidity, double& zhd, double& zwd);

/// Geometric range with the Sagnac (Earth rotation during signal travel) correction, m.
double geometricRange(const Eigen::Vector3d& sat_e, const Eigen::Vector3d& rx_e);

}  // namespace canyon::gnss
