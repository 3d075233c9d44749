/* The NSPP firmware image for the emulated Cortex-M4F (QEMU mps2-an386), built with the
 * capacities of nspp_fw_config.h. Placeholder until the planner and fleet land. */
#include <nspp/types.h>

#include "fw_io.h"

int main(void)
{
    fw_puts("nspp firmware image: ");
    fw_puts(nspp_status_str(NSPP_OK));
    fw_puts("\n");
    return 0;
}
