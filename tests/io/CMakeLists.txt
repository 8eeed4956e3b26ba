# tests of io/ (scene files, readers, command line, probes)
