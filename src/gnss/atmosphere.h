#pragma once
// Broadcast ionosphere and a priori troposphere models, and the Sagnac-corrected range.
//
// Ionosphere
//  - klobucharDelay: IS-GPS-200 20.3.3.5.2.5, the single-layer model at 350 km with the
//    geomagnetic-latitude approximation and the cosine day model; GPS time of day.
//  - klobucharDelayBds: BDS-SIS-ICD-B1I 5.2.4.7, the same 8-coefficient cosine model as
//    broadcast by BeiDou, evaluated as that ICD defines it: pierce point at 375 km on a
//    spherical Earth (R = 6378 km) by exact spherical geometry, GEOGRAPHIC (not geomagnetic)
//    latitude |phi_M| in the polynomials, period clamped to [72000, 172800] s, BDT time of day,
//    and the obliquity 1/sqrt(1 - (R cos E / (R + h))^2). It returns the B1I delay.
//  Both return metres of group delay at their reference frequency (GPS L1, BDS B1I); scale to
//  another carrier f by (f_ref / f)^2.
//
// Troposphere
//  - saastamoinenZenith: standard atmosphere (P0 = 1013.25 hPa, T0 = 15 C at h = 0, lapse
//    -6.5 K/km, relative humidity as given), Saastamoinen (1972) hydrostatic with the Davis et
//    al. (1985) gravity term, and the Saastamoinen wet delay 0.002277 (1255/T + 0.05) e.
//  - niellMapping: Niell (1996) hydrostatic (with height correction) and wet mapping functions,
//    seasonal term with phase DOY 28 (half a year later in the southern hemisphere).
//  - tropoDelay: zhd * m_dry + zwd * m_wet; 0 for heights outside [-500, 10000] m or el <= 0.
#include <Eigen/Core>

#include "common/geodesy.h"
#include "common/time.h"
#include "gnss/ephemeris.h"

namespace canyon::gnss {

/// Klobuchar (GPS) L1 ionospheric delay in metres. 0 if the coefficients are not valid.
double klobucharDelay(const Klobuchar& k, GpsTime t, const Geodetic& rx, const AzEl& azel);

/// BeiDou Klobuchar (BDS-SIS-ICD 5.2.4.7) B1I ionospheric delay in metres, from BDS coefficients.
double klobucharDelayBds(const Klobuchar& k, GpsTime t, const Geodetic& rx, const AzEl& azel);

/// Saastamoinen zenith delays with standard atmosphere (humidity 0.7 by default), mapped to
/// the elevation with the Niell mapping function (dry and wet). Returns slant delay, m.
double tropoDelay(GpsTime t, const Geodetic& rx, const AzEl& azel, double humidity = 0.7);

/// Niell (1996) dry and wet mapping functions at elevation el (rad).
void niellMapping(GpsTime t, const Geodetic& rx, double el, double& m_dry, double& m_wet);

/// Saastamoinen zenith hydrostatic and wet delays, m.
void saastamoinenZenith(const Geodetic& rx, double humidity, double& zhd, double& zwd);

/// Geometric range with the Sagnac (Earth rotation during signal travel) correction, m:
/// |sat - rx| + omega_e / c (x_s y_r - y_s x_r), both ECEF (satellite at transmission).
double geometricRange(const Eigen::Vector3d& sat_e, const Eigen::Vector3d& rx_e);

/// Time derivative of geometricRange for satellite velocity v_s and receiver velocity v_r:
/// u . (v_s - v_r) + omega_e / c (vx_s y_r + x_s vy_r - vy_s x_r - y_s vx_r), u from rx to sat.
double geometricRangeRate(const Eigen::Vector3d& sat_e, const Eigen::Vector3d& sat_vel_e,
                          const Eigen::Vector3d& rx_e, const Eigen::Vector3d& rx_vel_e);

}  // namespace canyon::gnss
