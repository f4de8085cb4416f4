// Keeps every stage library non-empty while its sources are being written.
