/** \file tool_paths.h
 *  \brief Checks of the tools' output paths, done before any work (PCL-free): an output never
 *         replaces an input, and an unwritable output is reported before a long fit, not after. */
#pragma once

#include <string>
#include <vector>

namespace pcl_simplex {
namespace tools {

/** \brief Whether a and b name the same file: std::filesystem::equivalent when both exist, else
 *  their weakly canonical forms are compared ("./a.pcd" and "a.pcd" match, so do two hard links). */
bool samePath(const std::string& a, const std::string& b);

/** \brief An output file is acceptable: it is none of inputs (samePath), not a folder, and its
 *  folder exists and lets a file be created in it (probed with a file that is removed at once).
 * \param[in] what how messages name it ("output", "-reference", ...)
 * \return false with error set otherwise */
bool checkOutputFile(const std::string& output, const std::vector<std::string>& inputs, std::string& error,
                     const std::string& what = "output");

/** \brief Creates folder (and its parents) when missing, and probes that a file can be created in it.
 * \return false with error set otherwise */
bool prepareOutputFolder(const std::string& folder, std::string& error);

/** \brief An input file none of outputs replaces; error names both. */
bool checkNotAnOutput(const std::string& input, const std::vector<std::string>& outputs, std::string& error);

} // namespace tools
} // namespace pcl_simplex
