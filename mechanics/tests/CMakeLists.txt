# mechanics layer unit tests are added here
