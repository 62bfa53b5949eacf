<?xml version="1.0" encoding="UTF-8"?>
<ISO11783_TaskData VersionMajor="4" VersionMinor="2" DataTransferOrigin="1"><PFD A="PFD1" C="Field 1" D="20000" E="CTR1"><PLN A="1"><LS