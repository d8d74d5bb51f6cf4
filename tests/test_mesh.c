#include "test.h"
static int placeholder(void) { return 0; }
TEST_MAIN(placeholder)
