<?xml version="1.0" encoding="UTF-8"?>
<ISO11783_TaskData VersionMajor="4" VersionMinor="2" DataTransferOrigin="1"><CTR A="CTR1" B="Customer"/></ISO11783_TaskData>