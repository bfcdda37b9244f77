"""Drawing functions.  They take ``ax=None`` (a new axes is made when omitted),
never compute a plan themselves, and return the artists they made.

One submodule per notebook topic; everything is re-exported here.
"""
