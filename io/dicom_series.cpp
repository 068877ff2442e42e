#include "io/dicom_series.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "io/header_text.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;
constexpr Uint32 kMaxReadLength = 4096;  // elements longer than this stay on disk until read

// One image's header, as far as ordering and decoding need it.
struct Image {
  std::string file, series, description, modality, syntax;
  std::int64_t rows = 0, columns = 0, frames = 1, instance = 0;
  int bits = 0, stored = 0, sign = 0, samples = 1;
  double slope = 1.0, intercept = 0.0, thickness = 0.0, between = 0.0;
  bool hasPosition = false, hasSpacing = false;
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  std::vector<std::array<double, 3>> positions;  // one per frame where known
  std::array<double, 2> pixel{1.0, 1.0};        // row spacing (y), column spacing (x)
  SourceMetadata metadata;
};

std::string str(DcmItem* item, const DcmTagKey& tag) {
  OFString v;
  return item->findAndGetOFStringArray(tag, v).good() ? header::trim(v.c_str()) : "";
}

std::vector<double> numbers(DcmItem* item, const DcmTagKey& tag) {
  std::vector<double> out;
  if (!item) return out;
  Float64 v = 0;
  for (unsigned long i = 0; item->findAndGetFloat64(tag, v, i).good(); ++i) out.push_back(v);
  return out;
}

// The first item of sequence `seq` in `item`, or nullptr.
DcmItem* firstItem(DcmItem* item, const DcmTagKey& seq, int index = 0) {
  DcmItem* out = nullptr;
  return item && item->findAndGetSequenceItem(seq, out, index).good() ? out : nullptr;
}

void readGeometry(DcmItem* ds, Image* im) {
  DcmItem* shared = firstItem(ds, DCM_SharedFunctionalGroupsSequence);
  DcmItem* measures = firstItem(shared, DCM_PixelMeasuresSequence);
  DcmItem* orient = firstItem(shared, DCM_PlaneOrientationSequence);
  for (DcmItem* src : {static_cast<DcmItem*>(ds), measures})
    if (src) {
      if (auto p = numbers(src, DCM_PixelSpacing); p.size() == 2) im->pixel = {p[0], p[1]}, im->hasSpacing = true;
      if (auto t = numbers(src, DCM_SliceThickness); !t.empty()) im->thickness = t[0];
      if (auto b = numbers(src, DCM_SpacingBetweenSlices); !b.empty()) im->between = b[0];
    }
  for (DcmItem* src : {static_cast<DcmItem*>(ds), orient})
    if (src)
      if (auto o = numbers(src, DCM_ImageOrientationPatient); o.size() == 6)
        std::copy(o.begin(), o.end(), im->orientation.begin());
  for (int f = 0; f < im->frames; ++f) {
    DcmItem* plane = firstItem(firstItem(ds, DCM_PerFrameFunctionalGroupsSequence, f), DCM_PlanePositionSequence);
    const auto p = numbers(plane ? plane : (f == 0 ? ds : nullptr), DCM_ImagePositionPatient);
    if (p.size() != 3) break;
    im->positions.push_back({p[0], p[1], p[2]});
  }
  im->hasPosition = static_cast<std::int64_t>(im->positions.size()) == im->frames;
}

void readMetadata(DcmItem* ds, SourceMetadata* m) {
  const struct { DcmTagKey tag; const char* key; bool personal; } kept[] = {
      {DCM_Manufacturer, "manufacturer", false}, {DCM_ManufacturerModelName, "model", false},
      {DCM_KVP, "voltage_kv", false},            {DCM_XRayTubeCurrent, "current_ma", false},
      {DCM_ExposureTime, "exposure_ms", false},  {DCM_StudyDate, "date", false},
      {DCM_AcquisitionDate, "acquisition_date", false}, {DCM_StudyDescription, "study", false},
      {DCM_InstitutionName, "institution", false},
      // The patient module; DICONDE uses it for the component (name, ID).
      {DCM_PatientName, "patient_name", true},   {DCM_PatientID, "patient_id", true},
      {DCM_PatientBirthDate, "patient_birth_date", true}, {DCM_PatientSex, "patient_sex", true},
      {DCM_OperatorsName, "operators_name", true}, {DCM_ReferringPhysicianName, "referring_physician", true}};
  for (const auto& k : kept) m->set(k.key, str(ds, k.tag), k.personal);
}

bool readImage(const std::string& file, Image* im) {
  DcmFileFormat ff;
  if (ff.loadFile(file.c_str(), EXS_Unknown, EGL_noChange, kMaxReadLength, ERM_autoDetect).bad()) return false;
  DcmDataset* ds = ff.getDataset();
  if (!ds->tagExists(DCM_PixelData)) return false;  // a DICOMDIR, a report, a presentation state...
  im->file = file;
  im->series = str(ds, DCM_SeriesInstanceUID);
  im->description = str(ds, DCM_SeriesDescription);
  im->modality = str(ds, DCM_Modality);
  im->syntax = DcmXfer(ds->getOriginalXfer()).getXferName();
  Uint16 u = 0;
  Sint32 n = 0;
  if (ds->findAndGetUint16(DCM_Rows, u).good()) im->rows = u;
  if (ds->findAndGetUint16(DCM_Columns, u).good()) im->columns = u;
  if (ds->findAndGetUint16(DCM_BitsAllocated, u).good()) im->bits = u;
  im->stored = ds->findAndGetUint16(DCM_BitsStored, u).good() ? u : im->bits;
  if (ds->findAndGetUint16(DCM_PixelRepresentation, u).good()) im->sign = u;
  if (ds->findAndGetUint16(DCM_SamplesPerPixel, u).good()) im->samples = u;
  if (ds->findAndGetSint32(DCM_NumberOfFrames, n).good() && n > 0) im->frames = n;
  if (ds->findAndGetSint32(DCM_InstanceNumber, n).good()) im->instance = n;
  if (auto s = numbers(ds, DCM_RescaleSlope); !s.empty()) im->slope = s[0];
  if (auto i = numbers(ds, DCM_RescaleIntercept); !i.empty()) im->intercept = i[0];
  readGeometry(ds, im);
  readMetadata(ds, &im->metadata);
  return true;
}

std::vector<std::string> dicomdirFiles(const std::string& dicomdir) {
  DcmFileFormat ff;
  if (ff.loadFile(dicomdir.c_str()).bad()) throw InputError(dicomdir, "cannot read the DICOMDIR");
  std::vector<std::string> files;
  DcmSequenceOfItems* records = nullptr;
  if (ff.getDataset()->findAndGetSequence(DCM_DirectoryRecordSequence, records).bad() || !records) return files;
  const fs::path dir = fs::path(dicomdir).parent_path();
  for (unsigned long i = 0; i < records->card(); ++i) {
    DcmItem* r = records->getItem(i);
    std::string id = str(r, DCM_ReferencedFileID);
    if (id.empty()) continue;
    std::replace(id.begin(), id.end(), '\\', '/');
    files.push_back((dir / id).string());
  }
  return files;
}

std::vector<std::string> candidateFiles(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    if (header::toLower(fs::path(path).filename().string()) == "dicomdir") return dicomdirFiles(path);
    return {path};
  }
  std::vector<std::string> files;
  for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || !it->is_regular_file(ec)) continue;
    if (header::toLower(name) == "dicomdir") return dicomdirFiles(it->path().string());
    files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::array<double, 3> cross(const std::array<double, 6>& o) {
  return {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
}
double dot(const std::array<double, 3>& a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void checkSameFormat(const Image& first, const Image& im) {
  if (im.samples != 1) throw InputError(im.file, "colour DICOM images (" + std::to_string(im.samples) + " samples per pixel) are not supported");
  if (im.rows != first.rows || im.columns != first.columns || im.bits != first.bits || im.sign != first.sign)
    throw InputError(im.file, "mixed sizes in series " + first.series + ": " + std::to_string(im.columns) + "x" +
                                  std::to_string(im.rows) + " " + std::to_string(im.bits) + "-bit, the first image (" +
                                  fs::path(first.file).filename().string() + ") is " + std::to_string(first.columns) + "x" +
                                  std::to_string(first.rows) + " " + std::to_string(first.bits) + "-bit");
  if (im.bits != 8 && im.bits != 16)
    throw InputError(im.file, std::to_string(im.bits) + "-bit DICOM pixels are not supported (8 or 16)");
}

struct Placed {
  DicomFrame frame;
  double along = 0.0;  // position along the normal, or the instance order
};

// Orders the frames and finds the slice spacing; throws for gaps, duplicates, uneven spacing.
double orderSlices(std::vector<Placed>* slices, bool positions, const Image& first) {
  std::stable_sort(slices->begin(), slices->end(), [](const Placed& a, const Placed& b) { return a.along < b.along; });
  if (!positions) return first.between > 0 ? first.between : first.thickness > 0 ? first.thickness : 1.0;
  if (slices->size() < 2) return first.between > 0 ? first.between : first.thickness > 0 ? first.thickness : 1.0;
  const double step = ((*slices)[1].along - (*slices)[0].along);
  for (std::size_t i = 1; i < slices->size(); ++i) {
    const double d = (*slices)[i].along - (*slices)[i - 1].along;
    const std::string here = (*slices)[i].frame.file + ((*slices)[i].frame.frame ? " frame " + std::to_string((*slices)[i].frame.frame) : "");
    if (d <= 1e-6) throw InputError(here, "two slices at one position (" + std::to_string((*slices)[i].along) + " along the normal)");
    if (std::abs(d - step) > std::max(0.01 * step, 1e-3)) {
      const bool gap = d > 1.5 * step;
      throw InputError(here, std::string(gap ? "a gap in the series" : "uneven slice spacing") + ": " + std::to_string(d) +
                                 " from the slice before, " + std::to_string(step) + " between the first two");
    }
  }
  return ((*slices).back().along - (*slices).front().along) / static_cast<double>(slices->size() - 1);
}

DicomSeries buildSeries(const std::vector<Image>& images) {
  const Image& first = images.front();
  for (const Image& im : images) checkSameFormat(first, im);
  bool positions = std::all_of(images.begin(), images.end(), [](const Image& im) { return im.hasPosition; });
  const std::array<double, 3> normal = cross(first.orientation);
  std::vector<Placed> slices;
  for (const Image& im : images)
    for (std::int64_t f = 0; f < im.frames; ++f) {
      Placed p{{im.file, static_cast<std::uint32_t>(f), im.slope, im.intercept}, 0.0};
      p.along = positions ? dot(normal, im.positions[static_cast<std::size_t>(f)].data())
                          : static_cast<double>(im.instance) * 1e6 + static_cast<double>(f);
      slices.push_back(p);
    }
  DicomSeries s;
  s.spacing = {first.pixel[1], first.pixel[0], orderSlices(&slices, positions, first)};
  for (const auto& p : slices) s.slices.push_back(p.frame);
  s.uid = first.series;
  s.description = first.description;
  s.modality = first.modality;
  s.rows = first.rows;
  s.columns = first.columns;
  s.bitsAllocated = first.bits;
  s.bitsStored = std::clamp(first.stored, 1, first.bits);
  s.isSigned = first.sign == 1;
  s.transferSyntax = first.syntax;
  s.metadata = first.metadata;
  if (positions) {
    const double* p0 = nullptr;
    for (const Image& im : images)
      for (std::int64_t f = 0; f < im.frames; ++f)
        if (im.file == s.slices.front().file && f == s.slices.front().frame) p0 = im.positions[static_cast<std::size_t>(f)].data();
    const std::array<double, 3> row{first.orientation[0], first.orientation[1], first.orientation[2]};
    const std::array<double, 3> col{first.orientation[3], first.orientation[4], first.orientation[5]};
    if (p0) s.origin = {dot(row, p0), dot(col, p0), dot(normal, p0)};
  }
  if (!positions) s.metadata.set("slice_order", "InstanceNumber (no ImagePositionPatient)");
  if (!first.hasSpacing) s.metadata.set("pixel_spacing", "none in the file: 1 1 assumed");
  s.metadata.set("modality", first.modality);
  s.metadata.set("transfer_syntax", first.syntax);
  return s;
}

}  // namespace

bool hasDicomPreamble(const std::string& file) {
  char magic[4] = {0, 0, 0, 0};
  std::ifstream in(file, std::ios::binary);
  in.seekg(128);
  in.read(magic, 4);
  return in && std::equal(magic, magic + 4, "DICM");
}

std::vector<DicomSeries> scanDicomSeries(const std::string& path, const std::string& uid) {
  std::map<std::string, std::vector<Image>> bySeries;
  for (const std::string& file : candidateFiles(path)) {
    Image im;
    if (readImage(file, &im)) bySeries[im.series].push_back(std::move(im));
  }
  if (bySeries.empty()) throw InputError(path, "no DICOM images (files with pixel data that DCMTK reads)");
  auto chosen = bySeries.end();
  if (!uid.empty()) chosen = bySeries.find(uid);
  else
    for (auto it = bySeries.begin(); it != bySeries.end(); ++it)
      if (chosen == bySeries.end() || it->second.size() > chosen->second.size()) chosen = it;
  if (chosen == bySeries.end()) {
    std::string list;
    for (const auto& [u, images] : bySeries) list += (list.empty() ? "" : ", ") + u;
    throw InputError(path, "no series " + uid + " (the series: " + list + ")");
  }
  std::vector<DicomSeries> out{buildSeries(chosen->second)};
  for (const auto& [u, images] : bySeries) {
    if (u == chosen->first) continue;
    DicomSeries s;
    s.uid = u;
    s.description = images.front().description;
    s.modality = images.front().modality;
    for (const Image& im : images)
      for (std::int64_t f = 0; f < im.frames; ++f) s.slices.push_back({im.file, static_cast<std::uint32_t>(f), 1.0, 0.0});
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace ctvdb::io
