// Compiled part of the stochastic layer (explicit instantiations for double).
