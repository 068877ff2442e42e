// DICOM and DICONDE scans (io/dicom_series.h: folders, DICOMDIRs, files, series, slice order),
// decoded with DCMTK one frame at a time (DcmPixelData::getUncompressedFrame: a multi-frame
// object is never decoded whole). Transfer syntaxes: uncompressed (little and big endian),
// deflate, RLE, JPEG baseline, extended and lossless, JPEG-LS; JPEG 2000 is refused (Debian's
// DCMTK has no decoder for it).
//
// Rescale slope and intercept are applied, without loss: with a slope of 1 and whole intercepts
// the values keep an integer type that holds them all (uint8, uint16 or int16, found from
// BitsStored and the intercepts), otherwise they are float32 (stored * slope + intercept).
// Personal fields of the patient module go to the metadata marked personal.
#pragma once
#include <string>

#include "io/slice_source.h"

namespace ctvdb::io {

// `series`: a SeriesInstanceUID, or empty for the largest series (stderr says so when there are
// several; `info` lists them under "source").
SliceSourcePtr openDicom(const std::string& path, const std::string& series = "");

}  // namespace ctvdb::io
