// Compiled part of the mechanics layer (explicit instantiations for double).
