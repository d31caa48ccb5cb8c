// Linked into every fuzz target: read_scan chooses the reader by content, so any target's
// mutated input can reach the Assimp-read formats. Assimp 5.2 leaks some of what it allocated
// when it gives up on a broken file (its COLLADA, glTF and FBX importers); that is Debian's
// library, not floorscan's readers, so its leaks are not reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }
