/**
 * \file noise.h
 * \brief How noisy the data is, relative to its sampling, and how many points to average.
 *
 * The external force pulls a vertex toward the mean of its k nearest data points. Averaging more
 * points cancels more noise but biases the fit: the mean of k points lies inside a curved surface
 * and, on thin parts, mixes both sides. The right k depends on the noise relative to the spacing:
 *
 *   noise ratio = median over points of (RMS distance of the point's k nearest neighbours to
 *                 their least-squares plane) / (median nearest-neighbour distance)
 *
 * One clean sample of a smooth surface scores about 0.1 (its neighbours depart from their plane
 * only by the surface's curvature over a few spacings), several registered scans of it about
 * 0.2-0.35 (the offsets between overlapping scans add to it); Gaussian noise raises the ratio
 * toward 1 as its standard deviation approaches the spacing. neighborsForNoise() maps the ratio to
 * k: the closest point (k = 1) on one clean sample, where any mean of several points lies inside
 * the curved surface; 4 on clean scans (enough to average the offsets between them, few enough to
 * stay on curved parts); growing linearly with the noise up to 32. The measurements behind the
 * mapping (uniform samples and merged scans with k = 1, 2, 4, 8; noisy scans and samples with
 * k = 4 ... 32) are in the README ("How it works"). Data with outliers averages at least 4
 * (kContaminatedShare).
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstddef>
#include <vector>

namespace pcl_simplex {

/** \brief estimateNoiseRatio()'s defaults: 16 neighbours at 2,000 sampled points. */
constexpr int kNoiseNeighbors = 16;
constexpr std::size_t kNoiseSamples = 2000;

/** \brief What estimateNoise() learns from the data's neighbourhoods. */
struct NoiseEstimate
{
  /** \brief The noise ratio (file documentation); 0 when it cannot be estimated. */
  double ratio = 0.0;
  /** \brief The noise's standard deviation in the data's units: the median over the sampled points
    *  of the RMS height of the point and its k nearest neighbours over their least-squares quadric
    *  (in their principal frame, with k + 1 - 6 degrees of freedom). Unlike the plane of the ratio,
    *  the quadric follows the surface's curvature across the neighbourhood, so a clean sample of a
    *  smooth surface scores about 0 and Gaussian noise of deviation s about s (the median of the
    *  RMS over 11 degrees of freedom is 0.97 s); offsets between registered scans count as noise. */
  double sigma = 0.0;
};

/** \brief NoiseEstimate of the data over a deterministic sample of at most max_samples points, with
  *  k nearest neighbours (3 to 64; the quadric needs k >= 9, else sigma is 0).
  * \throw InvalidInputError on a non-finite point, k out of range or max_samples = 0 */
NoiseEstimate estimateNoise(const std::vector<Vec3>& points, int k = kNoiseNeighbors,
                            std::size_t max_samples = kNoiseSamples, int threads = 0);

/** \brief Noise ratio of the data (see the file documentation), over a deterministic sample of at
  *  most max_samples points (every n-th point).
  * \param[in] points the data (finite)
  * \param[in] k neighbours of the plane fit, 3 to 64
  * \return 0 when there are at most k points or the spacing is 0 (all sampled points duplicated)
  * \throw InvalidInputError on a non-finite point, k out of range or max_samples = 0 */
double estimateNoiseRatio(const std::vector<Vec3>& points, int k = kNoiseNeighbors, std::size_t max_samples = kNoiseSamples,
                          int threads = 0);

/** \brief Number of nearest points the external force averages for a noise ratio: 1 up to 0.15,
  *  rising linearly to 4 at 0.2, 4 up to 0.25, then 4 + 40 (ratio - 0.25), rounded, at most 32
  *  (fitted to the measurements in the file documentation). A non-finite or negative ratio (noise
  *  unknown) gives 4. */
int neighborsForNoise(double ratio);

/** \brief When the isolated-point test (outliers.h) sets aside more than this share of the points
  *  (1 in 1,000), the data is taken for contaminated and the force averages at least
  *  kContaminatedNeighbors points whatever its noise ratio: the outliers near the surface stay, and
  *  the closest point follows each of them. Clean samples and scans lose none or a few in 10,000;
  *  uniform outliers in the data's box, about half of them (the others lie near the surface). The
  *  measurements are in the README ("How it works"). */
constexpr double kContaminatedShare = 1e-3;
constexpr int kContaminatedNeighbors = 4;

/** \brief Smallest eigenvalue of the symmetric 3x3 matrix [a00 a01 a02; a01 a11 a12; a02 a12 a22]
  *  (closed form, Smith 1961). */
double smallestSymmetricEigenvalue(double a00, double a01, double a02, double a11, double a12, double a22);

} // namespace pcl_simplex
