// DICOM and DICONDE (ASTM E2339) files grouped into series and put in slice order, read with
// DCMTK (Debian's libdcmtk-dev): headers only here (elements over 4 KB, the pixel data, stay on
// disk); io/dicom_reader.h decodes the frames.
//
// A series is every image with one SeriesInstanceUID (a multi-frame object is one image of many
// frames). Slices are ordered by ImagePositionPatient along the normal of ImageOrientationPatient
// (row x column direction); the slice spacing is the distance between neighbours and must be the
// same everywhere (1% or 1 um), so a missing slice (a gap), two at one position or an uneven
// spacing is an error naming the file. Without positions the slices are ordered by
// InstanceNumber and spaced by SpacingBetweenSlices, else SliceThickness. PixelSpacing gives x
// (columns) and y (rows). Every image must have the first's rows, columns, bits and sign.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/source_metadata.h"

namespace ctvdb::io {

struct DicomFrame {
  std::string file;
  std::uint32_t frame = 0;   // within a multi-frame file
  double slope = 1.0, intercept = 0.0;
};

struct DicomSeries {
  std::string uid, description, modality;
  std::vector<DicomFrame> slices;  // in slice order
  std::int64_t rows = 0, columns = 0;
  int bitsAllocated = 16, bitsStored = 16;
  bool isSigned = false;
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  std::array<double, 3> origin{0.0, 0.0, 0.0};  // the first slice's position in the image's own axes
  std::string transferSyntax;                   // of the first file
  SourceMetadata metadata;
};

// True if `file` has the 128-byte preamble and "DICM" of a DICOM Part 10 file.
bool hasDicomPreamble(const std::string& file);

// The series in a folder (every regular file with the DICM preamble, or the files a DICOMDIR in
// it names), a DICOMDIR, or one file. The first is the one to read: `uid`, or else the series
// with the most slices (the smallest UID among equals), sorted and checked; the others follow by
// UID with their uid, description, modality and slice count only. Throws InputError for no DICOM
// images, an unknown `uid` (listing the series), and for gaps, uneven spacing or mixed sizes in
// the chosen series (naming the file).
std::vector<DicomSeries> scanDicomSeries(const std::string& path, const std::string& uid = "");

}  // namespace ctvdb::io
