// Anchors the ctvdb_viewer library while it has no other sources.
namespace ctvdb::viewer {
int viewerLibraryAnchor() { return 0; }
}  // namespace ctvdb::viewer
