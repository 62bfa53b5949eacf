<?xml version="1.0"?>
<XFC><XFR A="PFD00001" B="1"/></XFC>