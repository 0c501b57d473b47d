/**
 * \file volume_reader.h
 * \brief Volume images from files through VTK's readers, as the PCL- and VTK-free
 *  pcl_simplex::VolumeImage of the core.
 *
 * | extension      | VTK reader              | notes                                              |
 * |----------------|-------------------------|----------------------------------------------------|
 * | .nhdr, .nrrd   | vtkNrrdReader           | detached data, also slices `data file: f.%d 1 N 1`  |
 * | .mhd, .mha     | vtkMetaImageReader      | detached .raw or LOCAL data                        |
 * | .vti           | vtkXMLImageDataReader   | VTK XML image data, the first scalar array         |
 *
 * Before VTK reads any voxel, the size of every raw data file is checked against the header (VTK
 * 9.1 reads a truncated slice or raw file without an error and leaves garbage or zeros): a missing
 * or short file, or one longer than the header describes, is an error. VTK's own error events are
 * turned into errors too. The image must have one scalar component and an axis-aligned grid.
 * Values become floats (exact for 8- and 16-bit data). Geometry is as VTK reports it: spacing,
 * origin, and the row order it chose (vtkNrrdReader flips the rows of "3D-left-handed" data).
 */
#pragma once

#include <pcl_simplex/core/volume_image.h>

#include <string>

namespace pcl_simplex {
namespace volume {

/** \brief Read a volume image (.nhdr, .nrrd, .mhd, .mha, .vti).
  * \throw InvalidInputError "<path>: <reason>" for an unknown extension, a missing or unreadable
  *        file, a header that does not match its data (missing, short or long data file), a VTK
  *        read error, several components, a rotated grid, or non-finite values */
VolumeImage readVolume(const std::string& path);

/** \brief True when the extension of path is one readVolume() knows (case-insensitive). */
bool isVolumeFile(const std::string& path);

} // namespace volume
} // namespace pcl_simplex
