# stochastic layer unit tests are added here
