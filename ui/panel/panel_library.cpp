// Anchors the ctvdb_panel library while it has no other sources.
namespace ctvdb::panel {
int panelLibraryAnchor() { return 0; }
}  // namespace ctvdb::panel
