#include <nspp/types.h>

const char *nspp_status_str(nspp_status s)
{
    switch (s) {
    case NSPP_OK: return "NSPP_OK";
    case NSPP_ERR_INVALID: return "NSPP_ERR_INVALID";
    case NSPP_ERR_CAPACITY: return "NSPP_ERR_CAPACITY";
    case NSPP_ERR_NO_PATH: return "NSPP_ERR_NO_PATH";
    case NSPP_ERR_RANGE: return "NSPP_ERR_RANGE";
    case NSPP_ERR_CONFIG: return "NSPP_ERR_CONFIG";
    }
    return "NSPP_ERR_UNKNOWN";
}
