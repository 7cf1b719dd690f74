/* The OpenHaptics HD API as app/hardware/touch_device.cc uses it, for the emulator in
 * tests/support/openhaptics_emulator (OpenHaptics itself is not in Debian). Same include path and
 * names as the real header; only the calls, types and enums the Touch backend uses.
 *
 * Values marked "OpenHaptics" are those of the OpenHaptics 3.4 headers (HD/hdDefines.h,
 * HD/hdScheduler.h); every other value is the emulator's own choice. The backend uses names only,
 * never values, so it compiles unchanged against the real header. */
#ifndef TELEOP_OPENHAPTICS_EMULATOR_HD_HD_H_
#define TELEOP_OPENHAPTICS_EMULATOR_HD_HD_H_

#ifdef __cplusplus
extern "C" {
#endif

/* types (the emulator's) */
typedef int HDint;
typedef unsigned short HDushort;
typedef double HDdouble;
typedef unsigned int HDenum;
typedef unsigned int HDerror;
typedef unsigned int HHD;
typedef const char* HDstring;
typedef unsigned int HDCallbackCode;
typedef unsigned long HDSchedulerHandle;

#define HDCALLBACK /* the calling convention: empty on Linux */
typedef HDCallbackCode(HDCALLBACK* HDSchedulerCallback)(void* pUserData);

/* errors: hdGetError() pops the calling thread's oldest pending error, or HD_SUCCESS */
typedef struct {
  HDerror errorCode;     /* HD_SUCCESS when there is none */
  int internalErrorCode; /* the driver's own code */
  HHD hHD;               /* the device it concerns */
} HDErrorInfo;

#define HD_SUCCESS 0x0000u /* the emulator's */
#define HD_DEVICE_ERROR(X) (((X).errorCode) != HD_SUCCESS)

/* devices */
#define HD_DEFAULT_DEVICE ((HDstring)0) /* OpenHaptics: NULL */
#define HD_INVALID_HANDLE 0xFFFFFFFFu   /* the emulator's */

/* scheduler */
#define HD_CALLBACK_DONE 0              /* OpenHaptics */
#define HD_CALLBACK_CONTINUE 1          /* OpenHaptics */
#define HD_MAX_SCHEDULER_PRIORITY 65535 /* OpenHaptics: 0xffff */

/* hdGetDoublev / hdGetIntegerv / hdSetDoublev parameters (the emulator's values) */
#define HD_CURRENT_BUTTONS 0x2000              /* HDint bit mask */
#define HD_CURRENT_POSITION 0x2050             /* 3 HDdouble, mm, device frame */
#define HD_CURRENT_TRANSFORM 0x2052            /* 16 HDdouble, column-major 4x4, mm */
#define HD_CURRENT_JOINT_ANGLES 0x2100         /* 3 HDdouble, rad */
#define HD_USABLE_WORKSPACE_DIMENSIONS 0x2551  /* 6 HDdouble: min x y z, max x y z, mm */
#define HD_CALIBRATION_STYLE 0x2555            /* HDint bit mask of HD_CALIBRATION_* styles */
#define HD_UPDATE_RATE 0x2600                  /* HDint, Hz */
#define HD_NOMINAL_MAX_STIFFNESS 0x2602        /* 1 HDdouble, N/mm */
#define HD_NOMINAL_MAX_FORCE 0x2603            /* 1 HDdouble, N */
#define HD_NOMINAL_MAX_CONTINUOUS_FORCE 0x2604 /* 1 HDdouble, N */
#define HD_CURRENT_FORCE 0x2700                /* 3 HDdouble, N, device frame */

/* hdEnable capabilities (the emulator's value) */
#define HD_FORCE_OUTPUT 0x4000

/* buttons (OpenHaptics) */
#define HD_DEVICE_BUTTON_1 (1 << 0)
#define HD_DEVICE_BUTTON_2 (1 << 1)

/* calibration (OpenHaptics) */
#define HD_CALIBRATION_OK 0x5000
#define HD_CALIBRATION_NEEDS_UPDATE 0x5001
#define HD_CALIBRATION_NEEDS_MANUAL_INPUT 0x5002
#define HD_CALIBRATION_ENCODER_RESET (1 << 0)
#define HD_CALIBRATION_AUTO (1 << 1)
#define HD_CALIBRATION_INKWELL (1 << 2)

/* device */
HHD hdInitDevice(HDstring pConfigName);
void hdDisableDevice(HHD hHD);
void hdBeginFrame(HHD hHD);
void hdEndFrame(HHD hHD);
void hdEnable(HDenum cap);

/* state */
void hdGetDoublev(HDenum pname, HDdouble* params);
void hdGetIntegerv(HDenum pname, HDint* params);
void hdSetDoublev(HDenum pname, const HDdouble* params);

/* errors */
HDErrorInfo hdGetError(void);
HDstring hdGetErrorString(HDerror errorCode);

/* calibration */
HDenum hdCheckCalibration(void);
void hdUpdateCalibration(HDenum style);

/* scheduler */
void hdStartScheduler(void);
void hdStopScheduler(void);
HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback pCallback, void* pUserData,
                                         HDushort nPriority);
void hdScheduleSynchronous(HDSchedulerCallback pCallback, void* pUserData, HDushort nPriority);
void hdUnschedule(HDSchedulerHandle hHandle);

#ifdef __cplusplus
}
#endif

#endif /* TELEOP_OPENHAPTICS_EMULATOR_HD_HD_H_ */
